// One bind_* function per concept of the core; module.cpp calls them all.
#pragma once

#include <nanobind/nanobind.h>

void bind_layout(nanobind::module_& m);
void bind_game(nanobind::module_& m);
void bind_vector_game(nanobind::module_& m);
void bind_learner(nanobind::module_& m);
void bind_transport(nanobind::module_& m);
void bind_competitors(nanobind::module_& m);
void bind_progress(nanobind::module_& m);
void bind_policy(nanobind::module_& m);
