#pragma once
/// @file
/// The criteria plan: which channels of a Run feed which criterion, found by crashreel's
/// channel names (head_ax/ay/az, chest_a*, pelvis_az or seat_az, lumbar_fz, torso_strap*,
/// femur*_fz), whatever file the Run came from (channel CSV, ISO-MME, ...), and the criteria
/// computed on them.
///
/// Filtering: each criterion has its SAE J211 class (head 1000, chest 180, DRI 180, lumbar 600,
/// straps 60, femurs 600). A channel already filtered at the source (Channel::cfc) is never
/// filtered twice: at the criterion's class it is used as it is; at a wider class (e.g. CFC
/// 1000 data for the chest's 180) the criterion's filter is applied, which the wider one does
/// not alter in the narrower passband; at a narrower class, or by a filter of unknown class
/// (cfc -1), it is used as it is and the report says so.
///
/// Sampling: the components of a resultant (and the straps summed for a total) must share one
/// time base; channels sampled differently are refused with a message naming them (no silent
/// resampling). Missing samples (NaN, ISO-MME NOVALUE) in a channel a criterion uses are
/// refused too.

#include <optional>
#include <string>
#include <vector>

#include "sim/injury/cfc.hpp"
#include "sim/injury/criteria.hpp"
#include "sim/injury/far.hpp"
#include "sim/injury/hic.hpp"
#include "sim/kinematics/run.hpp"

namespace crashreel::injury {

/// How a channel is named in reports: its column (`head_ax_g`) when it has no code, else its
/// name and code (`head_ax 11HEAD0000H3ACXA`, or the code alone when that is its name).
std::string ChannelLabel(const Channel& c);
/// Labels joined by ", ".
std::string ChannelLabels(const std::vector<const Channel*>& channels);

/// The acceleration components `<prefix>_ax`, `_ay`, `_az` present (in that order).
std::vector<const Channel*> AccelerationComponents(const Run& run, const std::string& prefix);

/// The channel in the units the criteria are defined in (accelerations in g, the rest SI),
/// brought to class `cfc` (0: no filter) as the file comment says. Throws Error naming the
/// channel's source on a missing sample or a non-uniform sampling the filter needs.
std::vector<double> ForCriterion(const Channel& c, int cfc,
                                 CfcConstant constant = CfcConstant::kSaeJ211);
/// What filtering `cfc` means for these channels, for reports: "" when crashreel filters them
/// all itself (or cfc is 0); else e.g. " (CFC 1000 at the source)", " (CFC 60 at the source,
/// narrower: used as is)", " (prefiltered at the source: used as is)".
std::string SourceFilterNote(const std::vector<const Channel*>& channels, int cfc);

/// The resultant of the prepared components (one component: its own signed values). Throws
/// Error when they are not sampled on one time base.
std::vector<double> Combine(const std::vector<const Channel*>& parts, int cfc,
                            CfcConstant constant = CfcConstant::kSaeJ211);
/// Throws Error unless every channel has the first one's sample times; `what` names the use
/// ("head resultant").
void RequireOneTimeBase(const std::vector<const Channel*>& channels, const std::string& what);

struct Peak {
  double value = 0, time = 0;
};
/// The largest sign * v and its time.
Peak MaxOf(std::span<const double> t, std::span<const double> v, double sign);

struct CriteriaOptions {
  bool filter = true;  ///< false: --no-filter
  std::optional<double> from, to;
};

struct HeadCriteria {
  std::vector<const Channel*> channels;
  int cfc = 0;
  std::string note;  ///< SourceFilterNote
  Peak peak;         ///< g
  HicResult hic15, hic36, hic;
  std::optional<HicResult> hic_interval;  ///< with --from/--to
  double si = 0;
  std::optional<double> clip_cumulative, clip_continuous;  ///< g, records of 3 ms or more
};

struct ChestCriteria {
  std::vector<const Channel*> channels;
  int cfc = 0;
  std::string note;
  Peak peak;
  double clip_cumulative = 0, clip_continuous = 0;
};

struct DriCriteria {
  const Channel* channel = nullptr;
  int cfc = 0;
  std::string note;
  DriResult dri;
};

struct LoadPeak {
  const Channel* channel = nullptr;
  Peak peak;  ///< N: tension for straps, compression (>= 0) for lumbar and femurs
};

struct LumbarCriteria {
  LoadPeak load;
  int cfc = 0;
  std::string note;
};

struct StrapCriteria {
  std::vector<LoadPeak> straps;
  std::optional<Peak> total;  ///< two straps
  int cfc = 0;
  std::string note;
};

struct FemurCriteria {
  std::vector<LoadPeak> femurs;
  int cfc = 0;
  std::string note;
};

/// The upper neck (neck_upper_my, with neck_upper_fz and _fx when present; CFC 600): peak
/// flexion and extension moments (SAE J211: flexion +My), axial tension and compression, shear;
/// the moments against the tolerances the seed report's conclusions give (FAA 1993 SOM-LA/TA
/// report: 144 lb·ft flexion, 42 lb·ft extension before injury). Not FAR 25.562 limits: the
/// rule has none for the neck, so they are reported beside the FAR checks, not in them.
struct NeckCriteria {
  const Channel* moment = nullptr;
  const Channel* axial = nullptr;  ///< may be null
  const Channel* shear = nullptr;  ///< may be null
  int cfc = 0;
  std::string note;
  Peak flexion, extension;    ///< N·m, both >= 0
  Peak tension, compression;  ///< N, >= 0 (axial given)
  Peak shear_peak;            ///< N, |Fx| (shear given)
  bool flexion_pass = true, extension_pass = true;
};

/// N·m: the seed report's neck moment tolerances (its conclusions), 144 and 42 lb·ft.
inline constexpr double kNeckFlexionToleranceLbFt = 144;
inline constexpr double kNeckExtensionToleranceLbFt = 42;

struct CriteriaResult {
  std::optional<HeadCriteria> head;
  std::optional<ChestCriteria> chest;
  std::optional<DriCriteria> dri;
  std::optional<LumbarCriteria> lumbar;
  std::optional<StrapCriteria> straps;
  std::optional<FemurCriteria> femurs;
  std::optional<NeckCriteria> neck;
  FarMeasures far;
  std::vector<FarCheck> checks;
};

/// Every criterion the run's channel names allow. Throws Error (naming run.source) when none
/// does, or on a channel the plan cannot use (missing samples, mixed sampling).
CriteriaResult EvaluateCriteria(const Run& run, const CriteriaOptions& options);

}  // namespace crashreel::injury
