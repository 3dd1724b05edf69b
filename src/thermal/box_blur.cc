#include "thermal/box_blur.h"

namespace handar {

void BoxBlur3::Apply(const cv::Mat& src, cv::Mat* dst) {
  CV_Assert(src.type() == CV_32FC1 && src.data != dst->data);
  const int rows = src.rows, cols = src.cols;
  dst->create(src.size(), CV_32FC1);
  row_sums_.create(src.size(), CV_64FC1);
  if (src.empty()) return;
  for (int y = 0; y < rows; ++y) {
    const float* s = src.ptr<float>(y);
    double* r = row_sums_.ptr<double>(y);
    for (int x = 0; x < cols; ++x) {
      const int left = x > 0 ? x - 1 : 0, right = x + 1 < cols ? x + 1 : cols - 1;
      r[x] =
          static_cast<double>(s[left]) + static_cast<double>(s[x]) + static_cast<double>(s[right]);
    }
  }
  constexpr double kScale = 1.0 / 9;
  for (int y = 0; y < rows; ++y) {
    const double* above = row_sums_.ptr<double>(y > 0 ? y - 1 : 0);
    const double* here = row_sums_.ptr<double>(y);
    const double* below = row_sums_.ptr<double>(y + 1 < rows ? y + 1 : rows - 1);
    float* d = dst->ptr<float>(y);
    for (int x = 0; x < cols; ++x)
      d[x] = static_cast<float>((above[x] + here[x] + below[x]) * kScale);
  }
}

}  // namespace handar
