// The dynamics algorithms compiled once for double.
#include "marmot/dynamics/detail/instantiate.hxx"

MARMOT_INSTANTIATE_DYNAMICS(double)
