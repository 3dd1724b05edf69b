// `make eval-thermal`: the Table 1 protocol of Kurz 5.2.1 on simulated sequences.
//   eval_thermal [--materials a,b,...] [--users 1,2,...] [--seed S]
#include <cstring>
#include <iostream>
#include <sstream>

#include "bench/thermal_eval.h"
#include "core/errors.h"

int main(int argc, char** argv) {
  handar::ThermalEvalOptions options;
  const auto split = [](const std::string& list) {
    std::vector<std::string> out;
    std::stringstream in(list);
    for (std::string item; std::getline(in, item, ',');) out.push_back(item);
    return out;
  };
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const bool has_value = i + 1 < argc;
      if (arg == "--materials" && has_value) {
        options.materials = split(argv[++i]);
      } else if (arg == "--users" && has_value) {
        for (const std::string& u : split(argv[++i])) options.users.push_back(std::stoi(u));
      } else if (arg == "--seed" && has_value) {
        options.seed = std::stoull(argv[++i]);
      } else {
        std::cerr << "usage: eval_thermal [--materials a,b] [--users 1,2] [--seed S]\n";
        return 2;
      }
    }
    std::cout << handar::FormatThermalTable(handar::EvaluateThermalProtocol(options));
  } catch (const handar::Error& e) {
    std::cerr << "eval_thermal: error: " << e.what() << "\n";
    return static_cast<int>(e.code());
  }
  return 0;
}
