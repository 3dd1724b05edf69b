#include "render/gltf_model.h"

#include <gtest/gtest.h>
