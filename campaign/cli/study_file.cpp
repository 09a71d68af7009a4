// The study file a subcommand names, read with its --set overrides.
#include "campaign/cli/commands.h"
#include "campaign/study.h"

namespace rockcut::cli {

Study load_study_file(const std::string& file, const std::vector<std::string>& set) {
  try {
    return load_study(file, "", set);
  } catch (const InputError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace rockcut::cli
