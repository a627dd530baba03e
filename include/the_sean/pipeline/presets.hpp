#pragma once
/// \file
/// Method presets and config resolution for `run`.
///
/// The resolved RunOptions are built in this order, each layer overriding the previous one:
///   1. in-class defaults;
///   2. configs/methods/<method>.yaml (esvo, esvo2, ts-the-sean, aa-the-sean, ts-event-count,
///      aa-event-count);
///   3. the dataset family's parameters: configs/mapping/<esvo|esvo2>_<rpg|mvsec|dsec>.yaml,
///      configs/datasets/<rpg|mvsec|dsec>.yaml (tracking, event-count, SEAN replay) and, if present,
///      configs/datasets/<family>_<esvo|esvo2>.yaml (what that estimator's own config changes);
///   4. user config files (--config, in order);
///   5. single key overrides "a.b.c=value" (--set, in order).
/// configs/ is embedded in the binary at build time; a directory given in TSB_CONFIG_DIR is
/// read instead (for editing presets without rebuilding).

#include <map>
#include <string>
#include <vector>

#include "the_sean/events/sequence.hpp"
#include "the_sean/pipeline/run_options.hpp"

namespace the_sean {

/// All files of configs/ by relative path.
const std::map<std::string, std::string>& EmbeddedConfigs();

/// Methods with a preset (sorted).
std::vector<std::string> MethodNames();
/// "rpg" | "mvsec" | "dsec" for a dataset format.
std::string DatasetFamily(DatasetFormat format);

struct ResolvedConfig {
  RunOptions options;
  std::vector<std::string> sources;  ///< what was applied, in order
};

/// Throws UsageError for an unknown method, ConfigError for bad files or keys.
ResolvedConfig ResolveRunOptions(const std::string& method, const std::string& family,
                                 const std::vector<std::string>& config_files,
                                 const std::vector<std::string>& sets);

/// Text of a preset file (embedded or from TSB_CONFIG_DIR); empty if absent.
std::string PresetText(const std::string& relative_path);

}  // namespace the_sean

namespace the_sean {

/// configs/sequences/<name>.yaml: one paper sequence, where it lives under a data root, its
/// evaluation window and the twin preset that mirrors it.
struct SequenceConfig {
  std::string name;          ///< e.g. rpg_box
  std::string dataset;       ///< rpg | mvsec | dsec
  std::string path;          ///< recording, relative to --data-root
  std::string gt;            ///< ground truth (TUM) relative to --data-root; empty = the dataset's own
  std::string calib;         ///< calibration override relative to --data-root; empty = search
  bool window_absolute = false;  ///< window in the recording's clock (true) or relative to the GT start
  double window_start_s = 0.0;
  double window_end_s = 0.0;    ///< 0 = to the end
  std::string twin_preset;   ///< simulator preset of its digital twin
  std::string paper_name;    ///< name in the paper's tables (box, indoor1, city04a, ...)
};

/// Loads and validates (unknown keys are errors); `name` defaults to the file stem.
SequenceConfig LoadSequenceConfig(const std::string& file_or_name);
/// Names of the embedded sequence configs (sorted).
std::vector<std::string> SequenceConfigNames();

}  // namespace the_sean
