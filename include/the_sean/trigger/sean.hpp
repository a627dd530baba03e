#pragma once
/// \file
/// SEAN trigger agents (paper section IV): network (sean_network.hpp), online Q-learning
/// (sean_agent.hpp), rewards (sean_reward.hpp), the policy (sean_policy.hpp) and OP counts
/// (sean_cost.hpp).

#include "the_sean/trigger/sean_agent.hpp"
#include "the_sean/trigger/sean_cost.hpp"
#include "the_sean/trigger/sean_network.hpp"
#include "the_sean/trigger/sean_options.hpp"
#include "the_sean/trigger/sean_policy.hpp"
#include "the_sean/trigger/sean_reward.hpp"
