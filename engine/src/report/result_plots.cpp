#include "mcb/report/result_plots.h"

#include "report/plot_json.h"

namespace mcb::report {

Expected<std::vector<Plot>> ResultPlots(std::string_view result_json, const std::string& display_name) {
  const Json result = Json::parse(result_json, nullptr, /*allow_exceptions=*/false);
  if (result.is_discarded()) return InputError{display_name, "not valid JSON", "bad_result"};
  if (!result.is_object() || !result.contains("points") || !result["points"].is_array())
    return InputError{display_name, "not a result document (no \"points\" array)", "bad_result"};
  std::vector<Plot> plots;
  try {
    const SweepShape shape = ShapeOf(result);
    AddBandPlots(result, shape, &plots);
    AddErrorbarPlots(result, shape, &plots);
    AddHeatmapPlots(result, shape, &plots);
    AddForestPlots(result, shape, &plots);
    AddMorrisPlots(result, shape, &plots);
    AddTornadoPlots(result, shape, &plots);
    AddDistributionPlots(result, shape, &plots);
    AddTimingPlots(result, shape, &plots);
  } catch (const Json::exception& e) {  // a member of the wrong type deep inside
    return InputError{display_name, std::string("malformed result: ") + e.what(), "bad_result"};
  }
  return plots;
}

}  // namespace mcb::report
