// Prior files (docs/evaluation.md, "The learned prior"): a template's fitted bone-direction densities, so that
// `keysketch poses` and `reconstruct` rank with what real motion looks like. `<template>.prior.json` beside a
// bundled template is loaded with it.
#pragma once

#include <string>
#include <vector>

#include "keysketch/core/direction_prior.h"
#include "keysketch/core/result.h"
#include "keysketch/core/skeleton.h"

namespace keysketch::io {

// Reads a prior for `skeleton`; its densities must be exactly those PriorLayout(skeleton) names.
Result<DirectionPrior> ReadPrior(const std::string& path, const Skeleton& skeleton);
Result<DirectionPrior> ParsePrior(const std::string& json_text, const std::string& name, const Skeleton& skeleton);
// The prior as JSON text; `fitted_on` lists the clips it came from.
std::string PriorToJson(const DirectionPrior& prior, const Skeleton& skeleton,
                        const std::vector<std::string>& fitted_on);

}  // namespace keysketch::io
