// dem_eval: evaluates the formulas drawn beside a run (drag laws, the 1-D bed balance, terminal
// velocity, Ergun, Richardson-Zaki, the plateaus and the v_mf fit) with the code the run used.
// Reads one JSON request on stdin and writes the answer as JSON on stdout
// (dem_node/node/formula_eval.hpp lists the questions); `coflux eval` runs it.
#include <CLI/CLI.hpp>
#include <iostream>
#include <iterator>

#include "dem_node/node/formula_eval.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "coflux dem_eval: reads a JSON request (the run's scene and the formulas to evaluate) on "
      "stdin, writes the answer as JSON on stdout"};
  CLI11_PARSE(app, argc, argv);
  try {
    const std::string text{std::istreambuf_iterator<char>(std::cin),
                           std::istreambuf_iterator<char>()};
    const auto request = nlohmann::json::parse(text);
    std::cout << coflux::dem::evaluate_formulas(request).dump() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "coflux eval: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
