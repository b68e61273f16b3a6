#pragma once
// Everything of marmot::dynamics.
#include "marmot/dynamics/aba.hpp"
#include "marmot/dynamics/com.hpp"
#include "marmot/dynamics/configuration.hpp"
#include "marmot/dynamics/crba.hpp"
#include "marmot/dynamics/data.hpp"
#include "marmot/dynamics/jacobian.hpp"
#include "marmot/dynamics/kinematics.hpp"
#include "marmot/dynamics/model.hpp"
#include "marmot/dynamics/rnea.hpp"
#include "marmot/dynamics/urdf.hpp"
