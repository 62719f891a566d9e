#include "sloshdock/mpc/attitude/attitude_reference.h"

#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"

namespace sloshdock::mpc {

namespace {

// Below this angle [rad] the quaternion-vector map uses its Taylor series (truncation error
// below 1e-17 there; the closed form loses no more than ~1e-13 relative above it).
constexpr double kSeriesAngle = 0.1;

// Over-damped modes switch from cosh/sinh to the two exponentials beyond this |r tau|, so
// that neither overflows on long horizons nor cancels on short ones.
constexpr double kExponentialSwitch = 1.0;

}  // namespace

AttitudeReference::AttitudeReference(const AttitudeTrackerSpec& spec) : spec_(spec) {
  ValidateAttitudeTrackerSpec(spec_);
  const double wn = spec_.bandwidth;
  const double zeta = spec_.damping;
  decay_ = zeta * wn;
  wn2_ = wn * wn;
  kappa_ = wn2_ * (1.0 - zeta) * (1.0 + zeta);
  root_ = std::sqrt(std::fabs(kappa_));
}

bool AttitudeReference::Plan(double t0, const Eigen::Vector3d& theta0,
                             const Eigen::Vector3d& theta_dot0) {
  valid_ = std::isfinite(t0) && theta0.allFinite() && theta_dot0.allFinite();
  if (!valid_) {
    t0_ = 0.0;
    theta0_.setZero();
    rate0_.setZero();
    return false;
  }
  t0_ = t0;
  theta0_ = theta0;
  rate0_ = theta_dot0;
  return true;
}

AttitudeReferenceSample AttitudeReference::Evaluate(double t) const {
  AttitudeReferenceSample sample;
  Evaluate(t, &sample);
  return sample;
}

void AttitudeReference::Evaluate(double t, AttitudeReferenceSample* out) const {
  if (!valid_) {
    *out = AttitudeReferenceSample();
    return;
  }
  const double tau = t - t0_;
  // The two modal functions times the envelope e = exp(-zeta wn tau): ec = e C(tau) and
  // es = e S(tau), where C and S solve y'' = -kappa y with C(0) = 1, C'(0) = 0 and S(0) = 0,
  // S'(0) = 1 (cos and sin / wd, 1 and tau, or cosh and sinh / r, by damping regime).
  double ec = 0.0, es = 0.0;
  const double x = root_ * tau;
  if (kappa_ > 0.0) {
    // Under-damped: C = cos(wd tau), S = sin(wd tau) / wd.
    const double e = portable::Exp(-decay_ * tau);
    ec = e * portable::Cos(x);
    es = e * (x == 0.0 ? tau : portable::Sin(x) / root_);
  } else if (kappa_ == 0.0) {
    // Critically damped: C = 1, S = tau.
    const double e = portable::Exp(-decay_ * tau);
    ec = e;
    es = e * tau;
  } else if (std::fabs(x) <= kExponentialSwitch) {
    // Over-damped, short times: C = cosh(r tau), S = sinh(r tau) / r.
    const double e = portable::Exp(-decay_ * tau);
    ec = e * portable::Cosh(x);
    es = e * (x == 0.0 ? tau : portable::Sinh(x) / root_);
  } else {
    // Over-damped, long times: the two real poles -zeta wn +- r separately.
    const double slow = portable::Exp((root_ - decay_) * tau);
    const double fast = portable::Exp((-root_ - decay_) * tau);
    ec = 0.5 * (slow + fast);
    es = 0.5 * (slow - fast) / root_;
  }
  // theta = theta0 ec + (theta0' + zeta wn theta0) es, differentiated with the modal
  // identities C' = -kappa S, S' = C; theta'' from the error dynamics themselves.
  out->theta = ec * theta0_ + es * (rate0_ + decay_ * theta0_);
  out->theta_dot = ec * rate0_ - es * (decay_ * rate0_ + wn2_ * theta0_);
  out->theta_ddot = -2.0 * decay_ * out->theta_dot - wn2_ * out->theta;
  QuaternionVectorFromRotationVector(out->theta, out->theta_dot, &out->quaternion_vector,
                                     &out->quaternion_vector_rate);
}

void AttitudeReference::Save(StateWriter* writer) const {
  writer->Value(spec_.bandwidth);
  writer->Value(spec_.damping);
  writer->Value(valid_);
  writer->Value(t0_);
  writer->Matrix(theta0_);
  writer->Matrix(rate0_);
}

void AttitudeReference::Load(StateReader* reader) {
  const double bandwidth = reader->Value<double>("attitude reference bandwidth");
  const double damping = reader->Value<double>("attitude reference damping");
  if (bandwidth != spec_.bandwidth || damping != spec_.damping) {
    reader->Fail("attitude reference saved with bandwidth " + FormatNumber(bandwidth) +
                 " and damping " + FormatNumber(damping) + ", this one has " +
                 FormatNumber(spec_.bandwidth) + " and " + FormatNumber(spec_.damping));
  }
  const bool valid = reader->Value<bool>("attitude reference validity");
  const double t0 = reader->Value<double>("attitude reference plan time");
  Eigen::Vector3d theta0, rate0;
  reader->Matrix("attitude reference theta0", &theta0);
  reader->Matrix("attitude reference rate0", &rate0);
  valid_ = valid;
  t0_ = t0;
  theta0_ = theta0;
  rate0_ = rate0;
}

Eigen::Vector3d AttitudeErrorVector(const Eigen::Quaterniond& q_ref, const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond e = q_ref.normalized().conjugate() * q.normalized();
  // Shortest rotation: q4 >= 0.
  const double sign = e.w() < 0.0 ? -1.0 : 1.0;
  const Eigen::Vector3d v = sign * e.vec();
  const double w = sign * e.w();
  const double s = v.norm();
  // theta = 2 atan2(|v|, q4) v / |v|; atan2(s, w) / s -> 1 / w as s -> 0 (error O(s^2)).
  if (s < 1e-12) return (2.0 / w) * v;
  return (2.0 * portable::Atan2(s, w) / s) * v;
}

Eigen::Vector3d QuaternionErrorVector(const Eigen::Quaterniond& q_ref, const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond e = q_ref.normalized().conjugate() * q.normalized();
  return e.w() < 0.0 ? Eigen::Vector3d(-e.vec()) : Eigen::Vector3d(e.vec());
}

void QuaternionVectorFromRotationVector(const Eigen::Vector3d& theta, const Eigen::Vector3d& theta_dot,
                                        Eigen::Vector3d* vector, Eigen::Vector3d* vector_rate) {
  // vec = f(x) theta with x = |theta|, f(x) = sin(x / 2) / x; its rate is
  // f theta' + g (theta . theta') theta with g(x) = f'(x) / x = (x/2 cos(x/2) - sin(x/2)) / x^3.
  const double x2 = theta.squaredNorm();
  const double x = std::sqrt(x2);
  double f = 0.0, g = 0.0;
  if (x < kSeriesAngle) {
    // f = sum_k (-1)^k x^2k / (2^(2k+1) (2k+1)!), g = f' / x term by term.
    f = 0.5 + x2 * (-1.0 / 48.0 + x2 * (1.0 / 3840.0 + x2 * (-1.0 / 645120.0 + x2 / 185794560.0)));
    g = -1.0 / 24.0 + x2 * (1.0 / 960.0 + x2 * (-1.0 / 107520.0 + x2 / 23224320.0));
  } else {
    const double s = portable::Sin(0.5 * x);
    const double c = portable::Cos(0.5 * x);
    f = s / x;
    g = (0.5 * x * c - s) / (x2 * x);
  }
  *vector = f * theta;
  *vector_rate = f * theta_dot + (g * theta.dot(theta_dot)) * theta;
}

}  // namespace sloshdock::mpc
