// Crocoddyl 3.2 includes Pinocchio 3 headers that Pinocchio 4 merged into one.
#pragma once
#include <pinocchio/spatial.hpp>
