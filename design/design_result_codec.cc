#include "design/design_result_codec.h"

#include <concepts>
#include <string>
#include <type_traits>
#include <vector>

namespace adaptune {
namespace {

// One field list per struct (below), read by both directions of the codec.
template <class M, class T>
concept Is = std::same_as<std::remove_const_t<M>, T>;

template <class A, class M>
requires Is<M, ErrorMetrics>
void Fields(A& a, M& m) { a(m.max_abs, m.mean_abs, m.rms, m.samples); }
template <class A, class M>
requires Is<M, OutputMetrics>
void Fields(A& a, M& m) {
  a(m.name, m.unit, m.whole, m.window, m.inter_sample, m.inter_sample_window);
}
template <class A, class M>
requires Is<M, ScenarioResult>
void Fields(A& a, M& m) {
  a(m.name, m.status, m.message, m.observer, m.observer_error, m.diverged_at_s, m.metrics,
    m.peak_command, m.final_estimates, m.term_values, m.effort_value, m.value, m.contraction);
}
template <class A, class M>
requires Is<M, Pole>
void Fields(A& a, M& m) {
  a(m.re, m.im, m.natural_frequency_rad_s, m.natural_frequency_hz, m.damping_ratio,
    m.time_constant_s, m.kind, m.share, m.dominant_coordinate, m.structural_zero, m.note);
}
template <class A, class M>
requires Is<M, PoleAnalysis>
void Fields(A& a, M& m) {
  a(m.t_s, m.mode, m.poles, m.stable, m.num_structural_zeros, m.max_response_frequency_hz,
    m.max_pole_frequency_hz, m.recommended_sampling_hz_with_observer,
    m.recommended_sampling_hz_without_observer, m.response_pole, m.uncovered_poles,
    m.with_observer_factor, m.without_observer_factor);
}
template <class A, class M>
requires Is<M, PoleCheck>
void Fields(A& a, M& m) {
  a(m.constraint, m.t_s, m.ok, m.error, m.analysis, m.max_abs_rad_s, m.min_damping,
    m.max_real_rad_s, m.adaptation_fraction);
}

// A field added to one of the structs above must be added to its list: the sizes below are those
// of the listed fields with libstdc++ on a 64-bit target (a mismatch stops the build there).
#if defined(__GLIBCXX__) && defined(__LP64__)
#define ADAPTUNE_CODEC_CHANGED "a result struct changed: update its field list below"
static_assert(sizeof(ErrorMetrics) == 32, ADAPTUNE_CODEC_CHANGED);
static_assert(sizeof(OutputMetrics) == 192, ADAPTUNE_CODEC_CHANGED);
static_assert(sizeof(ScenarioResult) == 240, ADAPTUNE_CODEC_CHANGED);
static_assert(sizeof(Pole) == 136, ADAPTUNE_CODEC_CHANGED);
static_assert(sizeof(PoleAnalysis) == 128, ADAPTUNE_CODEC_CHANGED);
static_assert(sizeof(PoleCheck) == 216, ADAPTUNE_CODEC_CHANGED);
#undef ADAPTUNE_CODEC_CHANGED
#endif

struct Writer {
  BatchWriter* w;
  template <class... T>
  void operator()(const T&... v) {
    (Item(v), ...);
  }
  template <class T>
  void Item(const T& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T> || std::is_same_v<T, std::string>)
      w->Put(v);
    else
      Fields(*this, v);
  }
  template <class T>
  void Item(const std::vector<T>& v) {
    w->Put(static_cast<std::uint64_t>(v.size()));
    for (const T& x : v) Item(x);
  }
};

struct Reader {
  BatchReader* in;
  template <class... T>
  void operator()(T&... v) {
    (Item(v), ...);
  }
  template <class T>
  void Item(T& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T> || std::is_same_v<T, std::string>)
      in->Get(&v);
    else
      Fields(*this, v);
  }
  template <class T>
  void Item(std::vector<T>& v) {
    std::uint64_t n = 0;
    in->Get(&n);
    v.resize(static_cast<std::size_t>(n));
    for (T& x : v) Item(x);
  }
};

}  // namespace

void SaveResult(const ScenarioResult& r, BatchWriter* w) {
  Writer a{w};
  Fields(a, r);
}
void LoadResult(BatchReader* in, ScenarioResult* r) {
  Reader a{in};
  Fields(a, *r);
}
void SaveResult(const PoleCheck& r, BatchWriter* w) {
  Writer a{w};
  Fields(a, r);
}
void LoadResult(BatchReader* in, PoleCheck* r) {
  Reader a{in};
  Fields(a, *r);
}

}  // namespace adaptune
