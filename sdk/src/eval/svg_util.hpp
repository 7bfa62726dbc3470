#pragma once
// Pieces shared by the SVG writers of the eval library (svg_plot.cpp, map_plot.cpp).

#include <cstddef>
#include <string>

namespace mcdt::eval::svg {

/// A line colour per series index (cycles).
const char* colour(std::size_t index);

/// Text with <, > and & escaped, for SVG and HTML.
std::string escape(const std::string& s);

/// A "nice" tick step (1, 2 or 5 times a power of ten) for about `count` ticks.
double nice_step(double span, int count);

}  // namespace mcdt::eval::svg
