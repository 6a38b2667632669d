// frame.json: the time, ego pose and velocity, the full sensor calibration, the people (id, kind,
// action, world-frame box) and the scene tags of one frame.
#pragma once

#include <nlohmann/json.hpp>

#include "sim/simulator.hpp"

namespace radar4d::app {

nlohmann::ordered_json frame_json(const sim::Simulator& simulator, const sim::SimulatedFrame& frame);

}  // namespace radar4d::app
