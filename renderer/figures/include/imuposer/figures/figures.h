// The paper's figures and table from results.json files (scoring/results.h), one series per dataset:
//   accuracy_by_group.svg/.pdf/.png   MPJVE per device-location group (the 12, fewest devices first), bars
//                                per series with ± one standard deviation (over the group's members)
//   accuracy_by_region.svg/.pdf/.png  MPJVE per body region (arms, legs, torso, head) for each group (one series), or
//                                per region a bar per series (several: each the mean over its combinations)
//   table.md, table.tex, table.csv  MPJRE °, MPJPE cm, MPJVE cm, jitter per combination, 1/2/3-device means and
//                                other sensor sets, per series
//   methods.md, methods.tex, methods.csv  the paper's Table 2 shape: a row per series (method), the four metrics of
//                                its 1-, 2- and 3-device means; then the methods' other sensor sets
//   sample_meshes.svg/.pdf/.png       (write_mesh_grid) meshes coloured by error, frames × combinations, with the colour bar
// Drawn with cairo (SVG, PDF and PNG from the same drawing), DejaVu Sans. Every file is written to a
// temporary name and renamed. The numbers drawn are exactly those of the results (tests read them back).
#pragma once
#include <string>
#include <vector>

#include "imuposer/gl/colour_map.h"
#include "imuposer/scoring/results.h"

namespace imuposer {

struct FigureSeries {
  std::string label;  // e.g. the dataset's name
  EvalResults results;
};

// The bar values of accuracy_by_group in drawing order: [series][group] MPJVE (NaN where a group is absent).
std::vector<std::vector<double>> group_figure_values(const std::vector<FigureSeries>& series);
// The region figure's values with several series: [series][region] (arms, legs, torso, head), each the mean
// of the series' combinations' region MPJVE (every combination counts the same, as in the group means).
std::vector<std::vector<double>> region_figure_values(const std::vector<FigureSeries>& series);

// The group names along its x axis (those present in any series, combination_groups() order).
std::vector<std::string> figure_groups(const std::vector<FigureSeries>& series);

// Writes the files above into `dir` (created); returns their paths. InputError for an unwritable folder.
std::vector<std::string> write_figures(const std::vector<FigureSeries>& series, const std::string& dir);

// sample_meshes.svg/.pdf/.png in `dir`: images[row][column] (PNG files, all one size; each a truth |
// prediction pair, as the caption says) under column labels and beside row labels, with the colour bar
// of `map` over 0 … max_m metres. A cell is `image_scale` × the image's pixel size in figure units (the
// PNG is drawn at 2×: 0.5 shows images at their own resolution there). Returns the paths.
std::vector<std::string> write_mesh_grid(const std::vector<std::string>& rows, const std::vector<std::string>& columns,
                                         const std::vector<std::vector<std::string>>& images, ColourMap map,
                                         double max_m, const std::string& dir, double image_scale = 1.0);

// trajectories.svg/.pdf/.png in `dir` (world mode, issue 31): the top view of the root's path (+X right, +Z down,
// as the front view's camera sees the floor) per sequence (rows) and combination (columns): the truth in grey,
// the prediction coloured by its horizontal distance from the truth (`map` over 0 … max_m metres), both from the
// truth's start (place_in_world); one scale per row, written in its label. paths[row][column] = (truth,
// prediction), per frame (x, z) metres. Returns the paths.
struct PathPair {
  std::vector<Eigen::Vector2d> truth, predicted;
};
std::vector<std::string> write_trajectory_figure(const std::vector<std::string>& rows,
                                                 const std::vector<std::string>& columns,
                                                 const std::vector<std::vector<PathPair>>& paths, ColourMap map,
                                                 double max_m, const std::string& dir);

}  // namespace imuposer
