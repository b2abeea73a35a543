#include "models/trajectory.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>

namespace adaptune {
namespace {

// Shortest round-trip text of a double ("-1", "0.1", "nan").
std::string Num(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

[[noreturn]] void Fail(const std::string& field, const std::string& value,
                       const std::string& rule) {
  throw std::invalid_argument(field + " = " + value + "; expected " + rule);
}

void RequireFinite(const std::string& field, double v) {
  if (!std::isfinite(v)) Fail(field, Num(v), "finite");
}

void RequirePositive(const std::string& field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) Fail(field, Num(v), "> 0 and finite");
}

std::string Index(const std::string& field, size_t i) {
  return field + "[" + std::to_string(i) + "]";
}

std::string Axes(int n) { return std::to_string(n) + (n == 1 ? " axis" : " axes"); }

void SetRest(int n, double* qd, double* qdd) {
  std::fill(qd, qd + n, 0.0);
  std::fill(qdd, qdd + n, 0.0);
}

// ---------------------------------------------------------------------------------------------
// (3.10)

// RT-robot trajectory (3.10), axes (r, phi).
class RtRobot final : public Trajectory {
 public:
  explicit RtRobot(double duration_s) : duration_s_(duration_s) {}
  int NumAxes() const override { return 2; }
  double Duration() const override { return duration_s_; }
  void Evaluate(double t, double* q, double* qd, double* qdd) const override {
    if (t < 0.0) {
      q[0] = 0.25;
      q[1] = 0.0;
      SetRest(2, qd, qdd);
    } else if (t <= 1.0) {
      // Exactly the thesis formulas (3.10) in the natural evaluation order (benchmark W1 compares
      // to 1e-9 relative).
      const double s = std::sin(2.0 * M_PI * t);
      const double c = std::cos(2.0 * M_PI * t);
      q[0] = 0.75 * t - 3.0 / (8.0 * M_PI) * s + 0.25;
      q[1] = M_PI / 2.0 * t - 0.25 * s;
      qd[0] = 0.75 - 0.75 * c;
      qd[1] = M_PI / 2.0 - M_PI / 2.0 * c;
      qdd[0] = 1.5 * M_PI * s;
      qdd[1] = M_PI * M_PI * s;
    } else {
      q[0] = 1.0;
      q[1] = M_PI / 2.0;
      SetRest(2, qd, qdd);
    }
  }
  std::string Describe() const override {
    return "rt_robot_3_10 (thesis eq. 3.10), 2 axes (r m, phi rad), 1 s motion + hold, duration " +
           Num(duration_s_) + " s";
  }

 private:
  double duration_s_;
};

// ---------------------------------------------------------------------------------------------
// (4.8)

// Simulated XY-table point-to-point trajectory (4.8), x_d = y_d.
class XyTable48 final : public Trajectory {
 public:
  explicit XyTable48(double duration_s) : duration_s_(duration_s) {}
  int NumAxes() const override { return 2; }
  double Duration() const override { return duration_s_; }
  void Evaluate(double t, double* q, double* qd, double* qdd) const override {
    double x = 0.0, xd = 0.0, xdd = 0.0;
    if (t > 1.0) {
      x = 1.0;
    } else if (t >= 0.0) {
      const double s = std::sin(2.0 * M_PI * t);
      x = t - s / (2.0 * M_PI);
      xd = 1.0 - std::cos(2.0 * M_PI * t);
      xdd = 2.0 * M_PI * s;
    }
    q[0] = q[1] = x;
    qd[0] = qd[1] = xd;
    qdd[0] = qdd[1] = xdd;
  }
  std::string Describe() const override {
    return "xy_table_4_8 (thesis eq. 4.8), 2 axes (x m, y m), 1 s motion + hold, duration " +
           Num(duration_s_) + " s";
  }

 private:
  double duration_s_;
};

// ---------------------------------------------------------------------------------------------
// Circle (4.12)

// Two-axis circle; CircleOptions defaults give (4.12).
class Circle final : public Trajectory {
 public:
  explicit Circle(const CircleOptions& o)
      : o_(o), duration_s_(o.duration_s > 0.0 ? o.duration_s : o.period_s) {}
  int NumAxes() const override { return 2; }
  double Duration() const override { return duration_s_; }
  void Evaluate(double t, double* q, double* qd, double* qdd) const override {
    const double w = 2.0 * M_PI / o_.period_s;
    const double theta = w * t + o_.phase_rad;
    const double c = std::cos(theta);
    const double s = std::sin(theta);
    const double dir = o_.counterclockwise ? -1.0 : 1.0;
    const double r = o_.radius;
    q[0] = o_.center_x - r * c;
    qd[0] = r * w * s;
    qdd[0] = r * w * w * c;
    q[1] = o_.center_y + dir * r * s;
    qd[1] = dir * r * w * c;
    qdd[1] = -dir * r * w * w * s;
  }
  std::string Describe() const override {
    return o_.name + ", 2 axes (x m, y m), centre (" + Num(o_.center_x) + ", " + Num(o_.center_y) +
           ") m, radius " + Num(o_.radius) + " m, period " + Num(o_.period_s) + " s, phase " +
           Num(o_.phase_rad) + " rad, " + (o_.counterclockwise ? "counterclockwise" : "clockwise") +
           ", cycle " + Num(duration_s_) + " s";
  }

 private:
  CircleOptions o_;
  double duration_s_;
};

// ---------------------------------------------------------------------------------------------
// Sine

// Per-axis sine/cosine; (5.18) is one configuration (XyTable518SineOptions).
// The same double, bit for bit (0 and -0 differ).
bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

class Sine final : public Trajectory {
 public:
  Sine(const SineOptions& o, double duration_s) : o_(o), duration_s_(duration_s) {
    // Axes with the same frequency and phase share the angle, so its sine and cosine are
    // evaluated once (the first kShared axes).
    for (std::size_t i = 0; i < o_.axes.size(); ++i) {
      const SineAxis& a = o_.axes[i];
      omega_.push_back(2.0 * M_PI * a.frequency_hz);
      int same = -1;
      for (std::size_t j = 0; j < i && j < kShared && same < 0; ++j)
        if (SameBits(o_.axes[j].frequency_hz, a.frequency_hz) &&
            SameBits(o_.axes[j].phase_rad, a.phase_rad))
          same = static_cast<int>(j);
      same_angle_.push_back(same);
    }
  }
  int NumAxes() const override { return static_cast<int>(o_.axes.size()); }
  double Duration() const override { return duration_s_; }
  void Evaluate(double t, double* q, double* qd, double* qdd) const override {
    double sines[kShared], cosines[kShared];
    for (size_t i = 0; i < o_.axes.size(); ++i) {
      const SineAxis& a = o_.axes[i];
      const double w = omega_[i];
      double s, c;
      if (same_angle_[i] >= 0) {
        s = sines[same_angle_[i]];
        c = cosines[same_angle_[i]];
      } else {
        const double theta = w * t + a.phase_rad;
        s = std::sin(theta);
        c = std::cos(theta);
      }
      if (i < kShared) {
        sines[i] = s;
        cosines[i] = c;
      }
      if (a.waveform == Waveform::kSine) {
        q[i] = a.offset + a.amplitude * s;
        qd[i] = a.amplitude * w * c;
        qdd[i] = -a.amplitude * w * w * s;
      } else {
        q[i] = a.offset + a.amplitude * c;
        qd[i] = -a.amplitude * w * s;
        qdd[i] = -a.amplitude * w * w * c;
      }
    }
  }
  std::string Describe() const override {
    std::string d = o_.name + ", " + Axes(NumAxes()) + ", cycle " + Num(duration_s_) + " s:";
    for (size_t i = 0; i < o_.axes.size(); ++i) {
      const SineAxis& a = o_.axes[i];
      d += (i ? "; " : " ") + Num(a.offset) + (a.amplitude < 0.0 ? " - " : " + ") +
           Num(std::abs(a.amplitude)) +
           (a.waveform == Waveform::kSine ? " sin(2 pi " : " cos(2 pi ") + Num(a.frequency_hz) +
           " Hz t" + (a.phase_rad != 0.0 ? " + " + Num(a.phase_rad) : "") + ")";
    }
    return d;
  }

 private:
  static constexpr std::size_t kShared = 16;
  SineOptions o_;
  double duration_s_;
  std::vector<double> omega_;    // 2 pi frequency_hz per axis [rad/s]
  std::vector<int> same_angle_;  // an earlier axis (< kShared) with the same angle, or -1
};

// ---------------------------------------------------------------------------------------------
// Quintic and constant

// Quintic rest-to-rest motion per axis, q0 before 0 and q1 after the motion.
class Quintic final : public Trajectory {
 public:
  explicit Quintic(const QuinticOptions& o) : o_(o) {}
  int NumAxes() const override { return static_cast<int>(o_.q0.size()); }
  double Duration() const override { return o_.duration_s; }
  void Evaluate(double t, double* q, double* qd, double* qdd) const override {
    const int n = NumAxes();
    if (t <= 0.0 || t >= o_.duration_s) {
      const std::vector<double>& p = t <= 0.0 ? o_.q0 : o_.q1;
      std::copy(p.begin(), p.end(), q);
      SetRest(n, qd, qdd);
      return;
    }
    const double T = o_.duration_s;
    const double s = t / T;
    const double s2 = s * s;
    const double s3 = s2 * s;
    const double p = s3 * (10.0 + s * (-15.0 + 6.0 * s));
    const double dp = s2 * (30.0 + s * (-60.0 + 30.0 * s)) / T;
    const double ddp = s * (60.0 + s * (-180.0 + 120.0 * s)) / (T * T);
    for (int i = 0; i < n; ++i) {
      const double delta = o_.q1[i] - o_.q0[i];
      q[i] = o_.q0[i] + delta * p;
      qd[i] = delta * dp;
      qdd[i] = delta * ddp;
    }
  }
  std::string Describe() const override {
    std::string d = "quintic, " + Axes(NumAxes()) + ", " + Num(o_.duration_s) + " s, from (";
    for (size_t i = 0; i < o_.q0.size(); ++i) d += (i ? ", " : "") + Num(o_.q0[i]);
    d += ") to (";
    for (size_t i = 0; i < o_.q1.size(); ++i) d += (i ? ", " : "") + Num(o_.q1[i]);
    return d + ") + hold";
  }

 private:
  QuinticOptions o_;
};

// A fixed point at rest.
class Constant final : public Trajectory {
 public:
  Constant(std::vector<double> q, double duration_s) : q_(std::move(q)), duration_s_(duration_s) {}
  int NumAxes() const override { return static_cast<int>(q_.size()); }
  double Duration() const override { return duration_s_; }
  void Evaluate(double /*t*/, double* q, double* qd, double* qdd) const override {
    std::copy(q_.begin(), q_.end(), q);
    SetRest(NumAxes(), qd, qdd);
  }
  std::string Describe() const override {
    std::string d = "constant, " + Axes(NumAxes()) + ", " + Num(duration_s_) + " s, at (";
    for (size_t i = 0; i < q_.size(); ++i) d += (i ? ", " : "") + Num(q_[i]);
    return d + ")";
  }

 private:
  std::vector<double> q_;
  double duration_s_;
};

// ---------------------------------------------------------------------------------------------
// Piecewise and repeated

// Segments concatenated in time, each evaluated at its local time.
class Piecewise final : public Trajectory {
 public:
  explicit Piecewise(std::vector<std::unique_ptr<Trajectory>> segments)
      : segments_(std::move(segments)) {
    double start = 0.0;
    for (const auto& s : segments_) {
      starts_.push_back(start);
      start += s->Duration();
    }
    total_ = start;
  }
  int NumAxes() const override { return segments_.front()->NumAxes(); }
  double Duration() const override { return total_; }
  void Evaluate(double t, double* q, double* qd, double* qdd) const override {
    if (t < 0.0) {
      segments_.front()->Evaluate(0.0, q, qd, qdd);
      SetRest(NumAxes(), qd, qdd);
      return;
    }
    if (t >= total_) {
      const Trajectory& last = *segments_.back();
      last.Evaluate(last.Duration(), q, qd, qdd);
      SetRest(NumAxes(), qd, qdd);
      return;
    }
    // Last segment whose start is <= t.
    const size_t i = std::upper_bound(starts_.begin(), starts_.end(), t) - starts_.begin() - 1;
    segments_[i]->Evaluate(t - starts_[i], q, qd, qdd);
  }
  std::string Describe() const override {
    std::string d = "piecewise, " + Axes(NumAxes()) + ", " + std::to_string(segments_.size()) +
                    " segments, " + Num(total_) + " s + hold: ";
    for (size_t i = 0; i < segments_.size(); ++i) {
      d += (i ? " | " : "") + segments_[i]->Describe();
    }
    return d;
  }

 private:
  std::vector<std::unique_ptr<Trajectory>> segments_;
  std::vector<double> starts_;  // T_i [s]
  double total_ = 0.0;          // sum of the segment durations [s]
};

// A cycle repeated a fixed number of times, then its end point held.
class Repeated final : public Trajectory {
 public:
  Repeated(std::unique_ptr<Trajectory> cycle, int cycles)
      : cycle_(std::move(cycle)), cycles_(cycles), period_(cycle_->Duration()) {
    total_ = cycles_ * period_;
  }
  int NumAxes() const override { return cycle_->NumAxes(); }
  double Duration() const override { return total_; }
  void Evaluate(double t, double* q, double* qd, double* qdd) const override {
    if (t < 0.0 || t >= total_) {
      cycle_->Evaluate(t < 0.0 ? 0.0 : period_, q, qd, qdd);
      SetRest(NumAxes(), qd, qdd);
      return;
    }
    cycle_->Evaluate(std::fmod(t, period_), q, qd, qdd);  // fmod is exact
  }
  std::string Describe() const override {
    return std::to_string(cycles_) + " x " + Num(period_) + " s cycles (" + Num(total_) +
           " s + hold) of: " + cycle_->Describe();
  }

 private:
  std::unique_ptr<Trajectory> cycle_;
  int cycles_;
  double period_;  // cycle length D [s]
  double total_;   // cycles * D [s]
};

// ---------------------------------------------------------------------------------------------
// Table

// Natural cubic spline second derivatives M_k at the knots (M_0 = M_{N-1} = 0) by the Thomas
// algorithm on
//   h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1}
//     = 6 ((y_{k+1} - y_k) / h_k - (y_k - y_{k-1}) / h_{k-1}),  k = 1 .. N-2.
std::vector<double> NaturalSplineSecondDerivatives(const std::vector<double>& t,
                                                   const std::vector<double>& y) {
  const int n = static_cast<int>(t.size());
  std::vector<double> m(n, 0.0);
  if (n < 3) return m;
  std::vector<double> c(n, 0.0);  // modified super-diagonal; m holds the modified rhs first
  for (int k = 1; k <= n - 2; ++k) {
    const double h0 = t[k] - t[k - 1];
    const double h1 = t[k + 1] - t[k];
    const double rhs = 6.0 * ((y[k + 1] - y[k]) / h1 - (y[k] - y[k - 1]) / h0);
    const double sub = k > 1 ? h0 : 0.0;
    const double denom = 2.0 * (h0 + h1) - sub * c[k - 1];
    c[k] = h1 / denom;
    m[k] = (rhs - sub * m[k - 1]) / denom;
  }
  for (int k = n - 3; k >= 1; --k) m[k] -= c[k] * m[k + 1];
  return m;
}

// Sampled trajectory: natural cubic spline (positions only) or cubic Hermite (with velocities).
class Table final : public Trajectory {
 public:
  // Exactly one of the two modes: spline (m_ = second derivatives at the knots) or Hermite
  // (v_ = velocities, a_ = accelerations or empty).
  Table(std::vector<double> t, std::vector<std::vector<double>> q,
        std::vector<std::vector<double>> v, std::vector<std::vector<double>> a)
      : t_(std::move(t)), q_(std::move(q)), v_(std::move(v)), a_(std::move(a)) {
    if (v_.empty()) ComputeNaturalSpline();
  }
  int NumAxes() const override { return static_cast<int>(q_.size()); }
  double Duration() const override { return t_.back(); }
  void Evaluate(double t, double* q, double* qd, double* qdd) const override {
    const int n = NumAxes();
    if (t < t_.front() || t > t_.back()) {
      const size_t k = t < t_.front() ? 0 : t_.size() - 1;
      for (int i = 0; i < n; ++i) q[i] = q_[i][k];
      SetRest(n, qd, qdd);
      return;
    }
    // Interval [t_k, t_{k+1}] containing t (the last one for t = t_back).
    size_t k = std::upper_bound(t_.begin(), t_.end(), t) - t_.begin() - 1;
    k = std::min(k, t_.size() - 2);
    const double h = t_[k + 1] - t_[k];
    if (v_.empty()) {
      const double b = (t - t_[k]) / h;
      const double a = 1.0 - b;
      for (int i = 0; i < n; ++i) {
        const std::vector<double>& y = q_[i];
        const std::vector<double>& m = m_[i];
        q[i] = a * y[k] + b * y[k + 1] +
               ((a * a * a - a) * m[k] + (b * b * b - b) * m[k + 1]) * h * h / 6.0;
        qd[i] = (y[k + 1] - y[k]) / h - (3.0 * a * a - 1.0) / 6.0 * h * m[k] +
                (3.0 * b * b - 1.0) / 6.0 * h * m[k + 1];
        qdd[i] = a * m[k] + b * m[k + 1];
      }
      return;
    }
    const double s = (t - t_[k]) / h;
    const double s2 = s * s;
    const double s3 = s2 * s;
    const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = s3 - 2.0 * s2 + s;
    const double h01 = -2.0 * s3 + 3.0 * s2, h11 = s3 - s2;
    const double d00 = 6.0 * s2 - 6.0 * s, d10 = 3.0 * s2 - 4.0 * s + 1.0;
    const double d01 = -d00, d11 = 3.0 * s2 - 2.0 * s;
    const double e00 = 12.0 * s - 6.0, e10 = 6.0 * s - 4.0, e01 = -e00, e11 = 6.0 * s - 2.0;
    for (int i = 0; i < n; ++i) {
      const double y0 = q_[i][k], y1 = q_[i][k + 1];
      const double v0 = v_[i][k], v1 = v_[i][k + 1];
      q[i] = h00 * y0 + h10 * h * v0 + h01 * y1 + h11 * h * v1;
      qd[i] = (d00 * y0 + d01 * y1) / h + d10 * v0 + d11 * v1;
      if (a_.empty()) {
        qdd[i] = (e00 * y0 + e01 * y1) / (h * h) + (e10 * v0 + e11 * v1) / h;
      } else {
        qdd[i] = (1.0 - s) * a_[i][k] + s * a_[i][k + 1];
      }
    }
  }
  std::string Describe() const override {
    std::string mode = v_.empty()   ? "natural cubic spline"
                       : a_.empty() ? "cubic Hermite (q, qd)"
                                    : "cubic Hermite (q, qd), linear qdd";
    return "table, " + Axes(NumAxes()) + ", " + std::to_string(t_.size()) + " samples on [" +
           Num(t_.front()) + ", " + Num(t_.back()) + "] s, " + mode + " + hold";
  }

 private:
  void ComputeNaturalSpline() {
    m_.clear();
    for (const std::vector<double>& y : q_) m_.push_back(NaturalSplineSecondDerivatives(t_, y));
  }

  std::vector<double> t_;               // sample times [s], strictly increasing
  std::vector<std::vector<double>> q_;  // [axis][sample] positions
  std::vector<std::vector<double>> v_;  // [axis][sample] velocities (Hermite) or empty
  std::vector<std::vector<double>> a_;  // [axis][sample] accelerations or empty
  std::vector<std::vector<double>> m_;  // [axis][sample] spline second derivatives (spline mode)
};

void ValidateAxisArrays(const std::string& field, const std::vector<std::vector<double>>& arrays,
                        size_t num_axes, size_t num_samples) {
  if (arrays.size() != num_axes) {
    Fail(field + ".size()", std::to_string(arrays.size()),
         std::to_string(num_axes) + " (one array per axis)");
  }
  for (size_t i = 0; i < arrays.size(); ++i) {
    if (arrays[i].size() != num_samples) {
      Fail(Index(field, i) + ".size()", std::to_string(arrays[i].size()),
           std::to_string(num_samples) + " (= table.t.size())");
    }
    for (size_t k = 0; k < num_samples; ++k) {
      RequireFinite(Index(Index(field, i), k), arrays[i][k]);
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Fourier

FourierTrajectory::FourierTrajectory(FourierOptions options) : o_(std::move(options)) {
  const size_t n = o_.q0.size();
  if (n == 0) Fail("fourier.q0.size()", "0", ">= 1 (one per joint)");
  for (size_t j = 0; j < n; ++j) RequireFinite(Index("fourier.q0", j), o_.q0[j]);
  RequirePositive("fourier.omega_f_rad_s", o_.omega_f_rad_s);
  for (const auto* m : {&o_.a, &o_.b}) {
    const std::string name = m == &o_.a ? "fourier.a" : "fourier.b";
    if (m->size() != n) {
      Fail(name + ".size()", std::to_string(m->size()),
           std::to_string(n) + " (one row per joint, as q0)");
    }
    for (size_t j = 0; j < n; ++j) {
      const auto& row = (*m)[j];
      if (row.empty()) Fail(Index(name, j) + ".size()", "0", ">= 1 harmonic");
      if (row.size() != o_.a[0].size()) {
        Fail(Index(name, j) + ".size()", std::to_string(row.size()),
             std::to_string(o_.a[0].size()) + " (L, as fourier.a[0])");
      }
      for (size_t l = 0; l < row.size(); ++l) RequireFinite(Index(Index(name, j), l), row[l]);
    }
  }
  duration_s_ = o_.duration_s;
  if (duration_s_ == 0.0) {
    duration_s_ = 2.0 * M_PI / o_.omega_f_rad_s;
  } else if (!(duration_s_ > 0.0) || !std::isfinite(duration_s_)) {
    Fail("fourier.duration_s", Num(duration_s_), "0 (one period) or > 0 and finite");
  }
  if (o_.offset != FourierOffset::kMean && o_.offset != FourierOffset::kStart) {
    Fail("fourier.offset", std::to_string(static_cast<int>(o_.offset)), "kMean or kStart");
  }
  constant_ = o_.q0;
  if (o_.offset == FourierOffset::kStart) {
    for (size_t j = 0; j < n; ++j)
      for (size_t l = 0; l < o_.b[j].size(); ++l)
        constant_[j] += o_.b[j][l] / (static_cast<double>(l + 1) * o_.omega_f_rad_s);
  }
}

void FourierTrajectory::Evaluate(double t, double* q, double* qd, double* qdd) const {
  const size_t n = o_.q0.size();
  const size_t harmonics = o_.a[0].size();
  for (size_t j = 0; j < n; ++j) {
    q[j] = constant_[j];
    qd[j] = 0.0;
    qdd[j] = 0.0;
  }
  for (size_t l = 0; l < harmonics; ++l) {
    const double w = static_cast<double>(l + 1) * o_.omega_f_rad_s;
    const double s = std::sin(w * t);
    const double c = std::cos(w * t);
    for (size_t j = 0; j < n; ++j) {
      const double a = o_.a[j][l];
      const double b = o_.b[j][l];
      q[j] += (a * s - b * c) / w;
      qd[j] += a * c + b * s;
      qdd[j] += w * (b * c - a * s);
    }
  }
}

std::string FourierTrajectory::Describe() const {
  return o_.name + ", " + Axes(NumAxes()) + ", L = " + std::to_string(NumHarmonics()) +
         " harmonics of omega_f = " + Num(o_.omega_f_rad_s) +
         " rad/s, q0 = " + (o_.offset == FourierOffset::kMean ? "mean" : "start point") +
         ", duration " + Num(duration_s_) + " s";
}

// ---------------------------------------------------------------------------------------------
// Factories

std::unique_ptr<Trajectory> RtRobotTrajectory(double duration_s) {
  if (!(duration_s >= 1.0) || !std::isfinite(duration_s)) {
    Fail("rt_robot.duration_s", Num(duration_s), ">= 1 and finite (the motion lasts 1 s)");
  }
  return std::make_unique<RtRobot>(duration_s);
}

std::unique_ptr<Trajectory> XyTable48Trajectory(double duration_s) {
  if (!(duration_s >= 1.0) || !std::isfinite(duration_s)) {
    Fail("xy_table_4_8.duration_s", Num(duration_s), ">= 1 and finite (the motion lasts 1 s)");
  }
  return std::make_unique<XyTable48>(duration_s);
}

std::unique_ptr<Trajectory> CircleTrajectory(const CircleOptions& options) {
  RequireFinite("circle.center_x", options.center_x);
  RequireFinite("circle.center_y", options.center_y);
  RequirePositive("circle.radius", options.radius);
  RequirePositive("circle.period_s", options.period_s);
  RequireFinite("circle.phase_rad", options.phase_rad);
  if (options.duration_s != 0.0) {
    if (!(options.duration_s > 0.0) || !std::isfinite(options.duration_s)) {
      Fail("circle.duration_s", Num(options.duration_s), "0 (= period_s) or > 0 and finite");
    }
  }
  return std::make_unique<Circle>(options);
}

std::unique_ptr<Trajectory> XyTable412Trajectory() {
  CircleOptions o;
  o.name = "xy_table_4_12 (thesis eq. 4.12)";
  return CircleTrajectory(o);
}

std::unique_ptr<Trajectory> SineTrajectory(const SineOptions& options) {
  if (options.axes.empty()) Fail("sine.axes.size()", "0", ">= 1");
  double min_frequency = 0.0;
  for (size_t i = 0; i < options.axes.size(); ++i) {
    const SineAxis& a = options.axes[i];
    const std::string prefix = Index("sine.axes", i);
    RequireFinite(prefix + ".offset", a.offset);
    RequireFinite(prefix + ".amplitude", a.amplitude);
    if (!(a.frequency_hz >= 0.0) || !std::isfinite(a.frequency_hz)) {
      Fail(prefix + ".frequency_hz", Num(a.frequency_hz), ">= 0 and finite");
    }
    RequireFinite(prefix + ".phase_rad", a.phase_rad);
    if (a.waveform != Waveform::kSine && a.waveform != Waveform::kCosine) {
      Fail(prefix + ".waveform", std::to_string(static_cast<int>(a.waveform)), "kSine or kCosine");
    }
    if (a.frequency_hz > 0.0 && (min_frequency == 0.0 || a.frequency_hz < min_frequency)) {
      min_frequency = a.frequency_hz;
    }
  }
  double duration_s = options.duration_s;
  if (duration_s == 0.0) {
    if (min_frequency == 0.0) {
      Fail("sine.duration_s", "0",
           "> 0 when no axis has frequency_hz > 0 (0 means 1 / smallest nonzero frequency_hz)");
    }
    duration_s = 1.0 / min_frequency;
  } else if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    Fail("sine.duration_s", Num(duration_s), "0 (auto) or > 0 and finite");
  }
  return std::make_unique<Sine>(options, duration_s);
}

SineOptions XyTable518SineOptions() {
  SineOptions o;
  SineAxis axis;
  axis.offset = 0.8;        // M = 800 mm
  axis.amplitude = -0.15;   // -R, R = 150 mm
  axis.frequency_hz = 0.5;  // f = 1/2 Hz
  axis.phase_rad = 0.0;
  axis.waveform = Waveform::kCosine;
  o.axes = {axis, axis};
  o.duration_s = 4.0;  // control cycle of 4 s (two periods)
  o.name = "xy_table_5_18 (thesis eq. 5.18, m)";
  return o;
}

std::unique_ptr<Trajectory> XyTable518Trajectory(int cycles) {
  if (cycles < 1) Fail("xy_table_5_18.cycles", std::to_string(cycles), ">= 1");
  return RepeatedTrajectory(SineTrajectory(XyTable518SineOptions()), cycles);
}

std::unique_ptr<Trajectory> QuinticTrajectory(const QuinticOptions& options) {
  if (options.q0.empty()) Fail("quintic.q0.size()", "0", ">= 1 (one entry per axis)");
  if (options.q1.size() != options.q0.size()) {
    Fail("quintic.q1.size()", std::to_string(options.q1.size()),
         std::to_string(options.q0.size()) + " (= quintic.q0.size())");
  }
  for (size_t i = 0; i < options.q0.size(); ++i) {
    RequireFinite(Index("quintic.q0", i), options.q0[i]);
    RequireFinite(Index("quintic.q1", i), options.q1[i]);
  }
  RequirePositive("quintic.duration_s", options.duration_s);
  return std::make_unique<Quintic>(options);
}

std::unique_ptr<Trajectory> ConstantTrajectory(std::vector<double> q, double duration_s) {
  if (q.empty()) Fail("constant.q.size()", "0", ">= 1 (one entry per axis)");
  for (size_t i = 0; i < q.size(); ++i) RequireFinite(Index("constant.q", i), q[i]);
  RequirePositive("constant.duration_s", duration_s);
  return std::make_unique<Constant>(std::move(q), duration_s);
}

std::unique_ptr<Trajectory> PiecewiseTrajectory(std::vector<std::unique_ptr<Trajectory>> segments) {
  if (segments.empty()) Fail("piecewise.segments.size()", "0", ">= 1");
  for (size_t i = 0; i < segments.size(); ++i) {
    const std::string field = Index("piecewise.segments", i);
    if (!segments[i]) Fail(field, "null", "a trajectory");
    if (segments[i]->NumAxes() != segments[0]->NumAxes()) {
      Fail(field + ".NumAxes()", std::to_string(segments[i]->NumAxes()),
           std::to_string(segments[0]->NumAxes()) + " (= piecewise.segments[0].NumAxes())");
    }
    RequirePositive(field + ".Duration()", segments[i]->Duration());
  }
  return std::make_unique<Piecewise>(std::move(segments));
}

std::unique_ptr<Trajectory> RepeatedTrajectory(std::unique_ptr<Trajectory> cycle, int cycles) {
  if (!cycle) Fail("repeated.cycle", "null", "a trajectory");
  if (cycles < 1) Fail("repeated.cycles", std::to_string(cycles), ">= 1");
  RequirePositive("repeated.cycle.Duration()", cycle->Duration());
  return std::make_unique<Repeated>(std::move(cycle), cycles);
}

std::unique_ptr<Trajectory> TableTrajectory(std::vector<double> t,
                                            std::vector<std::vector<double>> q_per_axis,
                                            std::vector<std::vector<double>> qd_per_axis,
                                            std::vector<std::vector<double>> qdd_per_axis) {
  if (t.size() < 2) Fail("table.t.size()", std::to_string(t.size()), ">= 2 samples");
  for (size_t k = 0; k < t.size(); ++k) {
    RequireFinite(Index("table.t", k), t[k]);
    if (k > 0 && !(t[k] > t[k - 1])) {
      Fail(
          Index("table.t", k), Num(t[k]),
          "> table.t[" + std::to_string(k - 1) + "] = " + Num(t[k - 1]) + " (strictly increasing)");
    }
  }
  if (t[0] < 0.0) Fail("table.t[0]", Num(t[0]), ">= 0 (times are absolute, from t = 0)");
  if (q_per_axis.empty()) Fail("table.q.size()", "0", ">= 1 (one array per axis)");
  ValidateAxisArrays("table.q", q_per_axis, q_per_axis.size(), t.size());
  if (!qd_per_axis.empty()) {
    ValidateAxisArrays("table.qd", qd_per_axis, q_per_axis.size(), t.size());
  }
  if (!qdd_per_axis.empty()) {
    if (qd_per_axis.empty()) {
      Fail("table.qd.size()", "0",
           std::to_string(q_per_axis.size()) + " when table.qdd is given (qdd needs qd)");
    }
    ValidateAxisArrays("table.qdd", qdd_per_axis, q_per_axis.size(), t.size());
  }
  return std::make_unique<Table>(std::move(t), std::move(q_per_axis), std::move(qd_per_axis),
                                 std::move(qdd_per_axis));
}

}  // namespace adaptune
