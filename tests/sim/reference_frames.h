// Frames rendered by the simulator before its speed-ups (tests/sim/data/reference_*.png; the
// hover_lawn frame was added later, drawn by the sped-up renderer, which draws the other four
// identically): a faster renderer must draw the same images. Half the default resolution and small
// textures keep the test short; the code paths are those of the full-size images.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "sim/simulate.h"
#include "sim_fixture.h"

namespace hvio::test {

struct ReferenceFrame {
  std::string name;      // tests/sim/data/reference_<name>.png
  std::string scenario;  // configs/sim/<scenario>.yaml
  std::string scene;
  double t_s;  // mid-exposure time of the left image
  // lawn.intersection: the references were drawn by the march (the default until 2026-12-17).
  std::string lawn_intersection = "march";
  int width_px = 320;  // the stored frames' width (height 200)
};

// Fast motion close to the lawn (4 blur poses), a helipad flight leg, asphalt at hover, the
// lawn at rest and at hover (its ray march on a coarse level of the grass relief).
inline std::vector<ReferenceFrame> referenceFrames() {
  return {{"oblique_lawn", "oblique_takeoff", "lawn", 3.75},
          {"flight_helipad", "long_flight", "helipad", 20.0},
          {"hover_asphalt", "vertical_takeoff", "asphalt", 12.0},
          {"rest_lawn", "vertical_takeoff", "lawn", 1.0},
          {"hover_lawn", "vertical_takeoff", "lawn", 15.0}};
}

// The reference frames and the lawn's among them met exactly, as `hvio simulate` draws the
// lawn by default (named exact_<name>).
inline std::vector<ReferenceFrame> defaultRendererFrames() {
  std::vector<ReferenceFrame> frames = referenceFrames();
  for (const ReferenceFrame& frame : referenceFrames()) {
    if (frame.scene != "lawn") continue;
    frames.push_back(frame);
    frames.back().name = "exact_" + frame.name;
    frames.back().lawn_intersection = "exact";
  }
  return frames;
}

// cached: albedo through an AlbedoCache (the default, render.albedo_cache_mb > 0) instead of
// the scene's per-sample albedo the references were drawn with. four_lanes: the renderer's
// passes take four pixels at once where the CPU can (the default).
inline cv::Mat1b renderReferenceFrame(const ReferenceFrame& frame, bool cached = false,
                                      bool four_lanes = true) {
  const sim::SimParams params =
      sim::loadScenario("configs/sim/" + frame.scenario + ".yaml",
                        {"camera.width=" + std::to_string(frame.width_px), "camera.height=200",
                         "scene_texture.size=512", "scene=" + frame.scene,
                         "lawn.intersection=" + frame.lawn_intersection});
  const Calibration calib = sim::makeCalibration(params);
  const auto scene = sim::makeScene(params);
  const sim::Trajectory trajectory = sim::makeTrajectory(params, *scene);
  const sim::Illumination illumination(params.illumination, params.seed);
  sim::CameraRenderer renderer(calib.cam0.model, params.render, 1.0);
  renderer.setRendersFourPixelsAtOnce(four_lanes);
  const sim::AlbedoCache cache(*scene, 64 << 20);
  return sim::renderExposure(renderer, *scene, cached ? &cache : nullptr, illumination, trajectory,
                             calib.cam0.T_b_c, frame.t_s, params.render.exposure_ms * 1e-3, 12345);
}

}  // namespace hvio::test
