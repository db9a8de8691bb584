// Pinocchio 4.0's constraint headers, for GCC 12.
//
// pinocchio/src/constraints/utils.hxx has a static_assert(false) in a primary template that it
// guards for GCC 11 only; GCC 12.2 (Debian 12) rejects it as well, although the template is
// never instantiated. Everything those headers include is included first, normally; then they
// are included with the guard's GCC 11 branch.
#pragma once

#include <Eigen/Core>
#include <boost/variant.hpp>
#include <pinocchio/algorithm/check-model.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/math.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization/serializable.hpp>
#include <pinocchio/spatial.hpp>

#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma push_macro("__GNUC__")
#undef __GNUC__
#define __GNUC__ 11
#include <pinocchio/constraints.hpp>
#pragma pop_macro("__GNUC__")
#else
#include <pinocchio/constraints.hpp>
#endif
