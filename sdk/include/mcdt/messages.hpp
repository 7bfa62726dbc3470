#pragma once
/// \file
/// All SDK message types. Include only the ones you use in headers; this is for apps.

#include "mcdt/messages/camera_info.hpp"
#include "mcdt/messages/command.hpp"
#include "mcdt/messages/detections.hpp"
#include "mcdt/messages/frame.hpp"
#include "mcdt/messages/pose.hpp"
#include "mcdt/messages/roi.hpp"
#include "mcdt/messages/scalar.hpp"
#include "mcdt/messages/track.hpp"
#include "mcdt/messages/world_measurement.hpp"
