// The dynamics algorithms compiled once for marmot::Jet (heavy: kept in its own translation unit).
#include "marmot/dynamics/detail/instantiate.hxx"

MARMOT_INSTANTIATE_DYNAMICS(::marmot::Jet)
