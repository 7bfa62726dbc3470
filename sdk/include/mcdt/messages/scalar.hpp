#pragma once
/// \file
/// Scalar: a single number. Used by demo pipelines, tests and benchmarks.

#include "mcdt/message_type.hpp"

namespace mcdt {

struct Scalar {
  double value = 0.0;
};

}  // namespace mcdt

MCDT_DECLARE_MESSAGE(mcdt::Scalar, "mcdt.Scalar", 1);
