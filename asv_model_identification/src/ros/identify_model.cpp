// identify_model --bag <bag> --output <model.yaml> [--source truth] [--window s] [--stride s]
//                [--config identification.yaml] [--base-config mb3d.yaml]
//                [--full-config-output mb3d_identified.yaml]
// Fits the paper's Table 1 parameters to a recording and writes the `model:` section of
// asv_estimation's mb3d.yaml / mbcf.yaml (and optionally a whole copy of the base configuration
// with that section replaced, which the estimators load as it is).
#include "bag_recording.h"

#include "asv_model_identification/identifier.h"
#include "asv_model_identification/model_yaml.h"
#include "asv_model_identification/options.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

namespace {

// On stdout for --help, on stderr after an error.
void usage(std::ostream& out = std::cerr) {
  out << "usage: identify_model --bag <bag> --output <model.yaml> [--source truth|sensors]\n"
         "         [--window s] [--stride s] [--config identification.yaml]\n"
         "         [--base-config mb3d.yaml] [--full-config-output mb3d_identified.yaml]\n";
}

double parsePositive(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !(v > 0.0)) {
    throw std::invalid_argument(flag + " needs a positive number of seconds, got '" + text + "'");
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace asv_model_identification;
  std::string bag, output, source = "truth", full_output;
  std::string config_path = ASV_MODEL_IDENTIFICATION_CONFIG_DIR "/identification.yaml";
  std::string base_path = ASV_ESTIMATION_CONFIG_DIR "/mb3d.yaml";
  double window_s = -1.0, stride_s = -1.0;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--help" || a == "-h") {
        usage(std::cout);
        return 0;
      }
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      const std::string value = argv[++i];
      if (a == "--bag") {
        bag = value;
      } else if (a == "--output") {
        output = value;
      } else if (a == "--source") {
        source = value;
      } else if (a == "--window") {
        window_s = parsePositive(a, value);
      } else if (a == "--stride") {
        stride_s = parsePositive(a, value);
      } else if (a == "--config") {
        config_path = value;
      } else if (a == "--base-config") {
        base_path = value;
      } else if (a == "--full-config-output") {
        full_output = value;
      } else {
        throw std::invalid_argument("unknown option " + a);
      }
    }
    if (bag.empty() || output.empty())
      throw std::invalid_argument("--bag and --output are required");
    if (source != "truth") {
      throw std::invalid_argument(
          "--source " + source +
          ": only 'truth' (/ground_truth/odometry) is implemented; the sensor path (gyro + "
          "GPS-differentiated velocity) is not");
    }
  } catch (const std::exception& e) {
    std::cerr << "identify_model: " << e.what() << "\n";
    usage();
    return 2;
  }

  try {
    IdentificationOptions options = loadIdentificationOptionsFile(config_path);
    if (window_s > 0.0) {
      options.window_s = window_s;
      if (stride_s <= 0.0) options.window_stride_s = window_s;
    }
    if (stride_s > 0.0) options.window_stride_s = stride_s;
    const std::string base_yaml = readFile(base_path);
    const asv_estimation::BoatModelParams prior = parseModelSection(extractModelSection(base_yaml));

    BagReadReport report;
    const Recording data = readTruthRecording(bag, prior, &report);
    std::printf("%s: %zu odometry messages (%zu rejected), %zu thrust commands (%zu rejected)\n",
                bag.c_str(), report.odometry_messages, data.rejectedMotion(),
                report.thrust_messages, report.rejected_thrust);
    const IdentificationResult result = identifyModel(data, prior, options);
    std::printf("prior: model section of %s (mass %.1f kg given)\n%s", base_path.c_str(),
                prior.mass_kg, result.summary.c_str());
    const std::vector<std::string> undetermined = result.undeterminedNames();
    if (!undetermined.empty()) {
      std::string names;
      for (const std::string& n : undetermined) names += " " + n;
      std::printf(
          "WARNING: not determined by this recording (more excitation needed), kept at the "
          "prior:%s\n",
          names.c_str());
    }

    const std::string section = modelSectionYaml(
        result.model, "Identified by asv_model_identification from " + bag +
                          "\nPaste over the model: section of mb3d.yaml / mbcf.yaml.");
    parseModelSection(section);  // the estimators must be able to load what is written
    writeFileAtomically(output, section);
    std::printf("wrote %s\n", output.c_str());
    if (!full_output.empty()) {
      writeFileAtomically(full_output,
                          replaceModelSection(base_yaml, modelSectionYaml(result.model, "")));
      std::printf("wrote %s (%s with the identified model)\n", full_output.c_str(),
                  base_path.c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << "identify_model: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
