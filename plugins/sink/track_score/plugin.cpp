#include <mcdt/plugin.hpp>

#include "track_score_node.hpp"

MCDT_PLUGIN("track_score", "Scores simulated fleets' tracks against the truth") {
  plugin.add<mcdt::nodes::TrackScoreNode>();
}
