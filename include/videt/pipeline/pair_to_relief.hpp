#pragma once
// relief_from_pair: a rectified stereo pair to its bas-relief model in one call — the VSA
// (stereo::StereoMatcher, as `videt stereo` computes the map) and the model of its dense
// disparity map (relief::ReliefModel::build, as `videt relief` builds one from that map). For one
// pair: a stream of pairs keeps one matcher and rebuilds one model in place
// (ReliefModel::rebuild), as run_pipeline does, so that no frame allocates.
#include "videt/image.hpp"
#include "videt/relief/relief_model.hpp"
#include "videt/stereo/matcher.hpp"
#include "videt/stereo/params.hpp"
#include "videt/thread_pool.hpp"

namespace videt::pipeline {

// left, right: 8-bit gray, rectified, of one size. The model is in mm (relief_model.hpp); its
// heights span the map's own disparity range unless relief_params.mapping fixes one. Throws
// videt::Error on images of unequal sizes, videt::ParameterError naming the StereoParams or
// ReliefParams field that is out of range.
inline relief::ReliefModel relief_from_pair(const ImageU8& left, const ImageU8& right,
                                            const stereo::StereoParams& stereo_params,
                                            const relief::ReliefParams& relief_params, ThreadPool& pool) {
    relief_params.validate();  // before the match, not after
    stereo::StereoMatcher matcher(stereo_params, left.width(), left.height(), pool);
    stereo::StereoResult result;
    matcher.compute(left, right, result);
    return relief::ReliefModel::build(result.disparity, relief_params);
}

// The same on a pool of every core, made for the call.
inline relief::ReliefModel relief_from_pair(const ImageU8& left, const ImageU8& right,
                                            const stereo::StereoParams& stereo_params = {},
                                            const relief::ReliefParams& relief_params = {}) {
    ThreadPool pool;
    return relief_from_pair(left, right, stereo_params, relief_params, pool);
}

}  // namespace videt::pipeline
