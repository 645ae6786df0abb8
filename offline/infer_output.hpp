#pragma once
// Human-readable and Graphviz renderings of one inference cycle (situate-infer).
#include <cstddef>
#include <string>

#include "inference/cycle.hpp"

namespace situate {

// The three trees drawn compactly (at most `tree_lines` lines each), chosen paths marked '*'.
std::string render_text(const CycleResult& cycle, const std::string& title, std::size_t tree_lines);

// One Graphviz digraph with a cluster per stage; the chosen paths are drawn bold.
std::string render_dot(const CycleResult& cycle, std::size_t tree_limit);

}  // namespace situate
