// `imuposer figure RESULTS.json [MORE.json …] --out DIR [--labels A,B,…]`: the figures and table of
// report/figures.h from results.json files, one series each.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "command_table.h"
#include "commands.h"
#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/figures/figures.h"

namespace imuposer::cli {

void add_figure(CLI::App& app) {
  auto* cmd = add_command(app, "figure");
  auto results = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto labels = std::make_shared<std::vector<std::string>>();
  cmd->add_option("results", *results, "results.json files (`imuposer eval` or `report`), one series each")->required();
  cmd->add_option("--out", *out, "Folder for the figures")->required();
  cmd->add_option("--labels", *labels, "Series names, comma-separated (default: the files' parent folder names)")
      ->delimiter(',');
  cmd->callback([=] {
    if (!labels->empty() && labels->size() != results->size())
      throw InputError("--labels: " + std::to_string(labels->size()) + " names for " + std::to_string(results->size()) +
                       " results files");
    std::vector<FigureSeries> series;
    for (std::size_t i = 0; i < results->size(); ++i) {
      const std::string& path = (*results)[i];
      const std::string text = read_text_file(path, "results file");
      const std::string parent = std::filesystem::absolute(path).parent_path().filename().string();
      series.push_back({labels->empty() ? parent : (*labels)[i], parse_results_json(text, path)});
    }
    const std::vector<std::string> written = write_figures(series, *out);
    std::cout << "wrote " << written.size() << " files to " << *out << "\n";
  });
}

}  // namespace imuposer::cli
