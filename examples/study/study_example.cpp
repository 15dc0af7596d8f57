// Tunes one shift at three overshoot limits through the mpctune libraries (mpctune::config,
// mpctune::study) and prints, for each, the verdict, the prediction horizon, the gains and the
// simulated overshoot. Exits 0 when the config's own spec passes.
//   study_example CONFIG.yaml
#include <fstream>
#include <iostream>
#include <sstream>
#include <variant>

#include "mpctune/config/config.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/study/study.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: study_example CONFIG.yaml\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  std::stringstream text;
  text << in.rdbuf();
  try {
    const mpctune::LoadedConfig loaded = mpctune::load_config(argv[1], text.str());
    const auto* spec = std::get_if<mpctune::TransientSpec>(&loaded.config.design.spec);
    if (spec == nullptr) {
      std::cerr << argv[1] << ": this example varies a transient spec; the config gives poles\n";
      return 2;
    }
    int code = 1;
    for (const double factor : {1.0, 0.5, 2.0}) {
      mpctune::Config config = loaded.config;
      std::get<mpctune::TransientSpec>(config.design.spec).overshoot = spec->overshoot * factor;
      mpctune::Study study;
      try {
        study = mpctune::run_study(mpctune::StudyCommand::kTune, config, false);
      } catch (const mpctune::Error& e) {
        std::cout << "overshoot " << spec->overshoot * factor
                  << ": invalid: " << mpctune::locate(e, loaded.source).what() << "\n";
        continue;
      }
      std::cout << "overshoot limit " << spec->overshoot * factor << ": "
                << (study.verdict == mpctune::Verdict::kPass ? "pass" : "fail: " + study.failure);
      if (study.mpc)
        std::cout << ", Np " << study.mpc->prediction_horizon << ", Kx " << study.mpc->gain.Kx << ", Ky "
                  << study.mpc->gain.Ky;
      if (study.closed_loop && study.closed_loop->scenarios.front().metrics)  // none when the run diverged
        std::cout << ", simulated overshoot " << study.closed_loop->scenarios.front().metrics->overshoot;
      std::cout << "\n";
      if (factor == 1.0) code = study.verdict == mpctune::Verdict::kPass ? 0 : 1;
    }
    return code;
  } catch (const mpctune::Error& e) {
    std::cerr << "study_example: " << e.what() << "\n";
    return 2;
  }
}
