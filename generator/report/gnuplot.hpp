#pragma once
// Running the report's gnuplot scripts, and the strings they hold. Shared by the plots and the
// animations (report_plots.cpp, animation*.cpp).
#include <filesystem>
#include <string>

namespace stvkc {

// Runs a script in its own folder: the scripts name their data and pictures relatively, so the
// whole set still works after it is moved out of the staging folder (and holds no absolute path).
void run_gnuplot(const std::filesystem::path& script);

// `text` as a gnuplot single-quoted string (a quote is doubled), to be shown as written: every
// title, key and label that holds a scene's name, a label or a path is followed by noenhanced,
// so that _ ^ { } @ & are not read as markup (an underscore in a name became a subscript).
std::string gnuplot_quoted(const std::string& text);

}  // namespace stvkc
