// SPDX-License-Identifier: MIT
#pragma once
// The locomotion of the dissertation's section 5.3 around the half gait (baleka_gait.hpp), one
// header per stage: the gait candidates (contact-order search with Backward Euler over table 4,
// transfer of each order to Radau-2, seeded restarts; baleka_search.hpp), the acceleration from
// standby and the deceleration back to it (5.3.2-5.3.3; baleka_transitions.hpp), and the
// stitched trajectory with the controller export (eq. 32; baleka_stitch.hpp). baleka_pipeline.hpp
// runs them as one job.

#include "baleka_search.hpp"
#include "baleka_stitch.hpp"
#include "baleka_transitions.hpp"
