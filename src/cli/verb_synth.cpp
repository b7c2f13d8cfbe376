// slamtune synth: renders a synthetic rectified stereo sequence of a street with exact ground
// truth, in the KITTI odometry layout or, distorted and unrectified, in EuRoC's ASL layout (see
// docs/usage/synth.md).
#include <unistd.h>

#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "synth/sequence_generator.hpp"
#include "synth/synth_options.hpp"

namespace {

struct SynthArguments {
  std::string out;
  std::string trajectory = "curves";
  std::string layout = "kitti";
  std::string camera_model = "radtan";
  std::string textures;
  bool quiet = false;
  slamtune::synth::SynthOptions options;
  slamtune::synth::PhotonTransfer photon_transfer;  // used when --light is given
};

const slamtune::cli::VerbRegistrar reg{
    20, "synth", [](CLI::App& app, int& exit_code) {
      auto args = std::make_shared<SynthArguments>();
      auto& o = args->options;
      auto* sub = app.add_subcommand(
          "synth",
          "Render a synthetic stereo sequence of a street with exact ground truth (KITTI layout: "
          "image_0/, image_1/, times.txt, calib.txt, poses.txt, synth.yaml)");
      sub->add_option("--out", args->out, "output folder (created if missing)")->required();
      auto* preset = sub->add_option("--preset", o.preset,
                                     "camera: kitti (1241x376) or small (640x192); with --layout "
                                     "euroc: euroc (752x480, the default) or small (376x240)")
                         ->capture_default_str();
      sub->add_option("--layout", args->layout,
                      "kitti (rectified, 10 Hz) or euroc (ASL folder mav0/: distorted images at "
                      "20 Hz, body-frame ground truth at 200 Hz)")
          ->capture_default_str();
      auto* camera_model =
          sub->add_option("--camera-model", args->camera_model,
                          "with --layout euroc: the lens, pinhole, radtan (EuRoC) or equidistant "
                          "(TUM-VI)")
              ->capture_default_str();
      sub->add_option("--frames", o.frames, "number of stereo pairs (10 Hz, ~1 m apart)")
          ->capture_default_str();
      sub->add_option("--trajectory", args->trajectory, "straight, curves or loop (closes)")
          ->capture_default_str();
      sub->add_option("--seed", o.seed, "seed of the street, textures, motion and noise")
          ->capture_default_str();
      sub->add_option("--textures", args->textures,
                      "folder of PNG/JPG photographs to map onto the surfaces");
      sub->add_option("--noise", o.noise_sigma, "Gaussian sensor noise sigma, grey levels")
          ->capture_default_str();
      sub->add_option("--exposure-drift", o.exposure_drift,
                      "amplitude of slow exposure changes (0.2 = +-20 %)")
          ->capture_default_str();
      sub->add_flag("--motion-blur", o.motion_blur, "average 4 sub-frames over a 20 ms shutter");
      auto& p = args->photon_transfer;
      auto* light = sub->add_option(
          "--light", p.light,
          "low light: fraction (0, 1] of the clean render's light reaching the sensor; adds "
          "photon shot noise, read noise and analogue gain");
      auto* per_level =
          sub->add_option("--electrons-per-level", p.electrons_per_level,
                          "with --light: electrons per grey level at gain 1 (full well 255x)")
              ->capture_default_str();
      auto* read_noise =
          sub->add_option("--read-noise", p.read_noise, "with --light: read noise, electrons")
              ->capture_default_str();
      auto* gain = sub->add_option("--gain", p.gain,
                                   "with --light: analogue gain (1: the image is as dark as "
                                   "its light)")
                       ->capture_default_str();
      sub->add_option("--edge-samples", o.edge_samples,
                      "anti-aliasing samples at geometric edges (1 = off)")
          ->capture_default_str();
      sub->add_option("--threads", o.threads, "rendering threads (output does not depend on it)")
          ->capture_default_str();
      sub->add_flag("--quiet", args->quiet, "no progress line");
      sub->callback([args, &exit_code, light, per_level, read_noise, gain, preset, camera_model] {
        auto options = args->options;
        options.layout = slamtune::synth::synth_layout_from_string(args->layout);
        if (options.layout == slamtune::synth::SynthLayout::euroc) {
          if (preset->count() == 0) options.preset = "euroc";
          options.camera_model = slamtune::synth::camera_model_from_string(args->camera_model);
        } else if (camera_model->count() > 0) {
          throw slamtune::InputError("--camera-model", 0,
                                     "the kitti layout is rectified pinhole: give --layout euroc "
                                     "for a distorting lens");
        }
        if (light->count() > 0) {
          options.photon_transfer = args->photon_transfer;
        } else {
          for (const CLI::Option* sensor : {per_level, read_noise, gain})
            if (sensor->count() > 0)
              throw slamtune::InputError(sensor->get_name(), 0,
                                         "describes the camera in low light: give --light F "
                                         "(the fraction of the light, (0, 1]) with it");
        }
        options.trajectory = slamtune::synth::trajectory_kind_from_string(args->trajectory);
        options.textures_dir = args->textures;
        const bool quiet = args->quiet;
        // On a terminal one line redrawn in place; in a log (not a terminal) no '\r', only the
        // last line.
        const bool terminal = ::isatty(STDERR_FILENO) == 1;
        const auto summary = slamtune::synth::generate_sequence(
            options, args->out, [quiet, terminal](int frame, int frames) {
              if (quiet) return;
              const bool last = frame + 1 == frames;
              if (terminal && (last || (frame + 1) % 10 == 0))
                std::cerr << fmt::format("\rslamtune synth: frame {}/{}", frame + 1, frames)
                          << (last ? "\n" : "") << std::flush;
              else if (!terminal && last)
                std::cerr << fmt::format("slamtune synth: frame {}/{}\n", frame + 1, frames);
            });
        std::cout << fmt::format(
            "wrote {} stereo pairs ({}x{}, {:.1f} m of street, {} objects) to {} in {:.2f} s "
            "({:.2f} pairs/s; render {:.2f} s, write {:.2f} s)\n",
            summary.frames, summary.rig.width, summary.rig.height, summary.path_length,
            summary.primitives, args->out, summary.seconds_total,
            summary.frames / summary.seconds_total, summary.seconds_render, summary.seconds_write);
        exit_code = slamtune::kExitOk;
      });
    }};

}  // namespace
