#include "h2vtol/engine/uq/rare_event.hpp"

#include "math_policy.hpp"

#include <nlopt.h>

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <complex>
#include <exception>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <type_traits>
#include <utility>

#include "h2vtol/models/error.hpp"
#include "h2vtol/numerics/inverse_normal.hpp"
#include "h2vtol/numerics/philox.hpp"

namespace h2vtol {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kZ95 = 1.959963984540054;  // Phi^-1(0.975)

// --- Randomness ---------------------------------------------------------------------------------
// Philox4x32-10 keyed by the seed's two 32-bit halves (as sampler.cpp's philox_key). The counter is
// (a, b, c, tag): a, b the sample index's halves (or chain, step), c the dimension pair or the
// component, tag = kind | level << 4 | stream << 12, so every estimator, level and stream draws
// from its own counters.
enum class Kind : std::uint32_t { importance = 1, monte_carlo = 2, subset_level0 = 3, subset_move = 4 };
constexpr std::uint64_t kMaxStream = std::uint64_t{1} << 20;
constexpr int kMaxLevels = 255;

struct Key {
  std::uint32_t k0, k1;
};
Key key_of(std::uint64_t seed) {
  return {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)};
}
std::uint32_t tag_of(Kind kind, int level, std::uint64_t stream) {
  return static_cast<std::uint32_t>(kind) | (static_cast<std::uint32_t>(level) << 4) |
         (static_cast<std::uint32_t>(stream) << 12);
}
Philox4x32Block words(Key key, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t tag) {
  return philox4x32<10>({a, b, c, tag}, key.k0, key.k1);
}
// A uniform strictly inside (0, 1) (inverse_normal is finite there).
double open_unit(std::uint32_t a, std::uint32_t b) {
  return std::clamp(philox_unit53(a, b), 0x1p-53, 1.0 - 0x1p-53);
}
// The dim standard normals of sample `index`: dimensions 2p, 2p + 1 from the words of pair p.
void standard_normals(Key key, std::uint64_t index, std::uint32_t tag, int dim, double* z) {
  const auto lo = static_cast<std::uint32_t>(index), hi = static_cast<std::uint32_t>(index >> 32);
  for (int p = 0; 2 * p < dim; ++p) {
    const Philox4x32Block w = words(key, lo, hi, static_cast<std::uint32_t>(p), tag);
    z[2 * p] = vm::inverse_normal_one(open_unit(w.w0, w.w1));
    if (2 * p + 1 < dim) z[2 * p + 1] = vm::inverse_normal_one(open_unit(w.w2, w.w3));
  }
}

// --- Evaluation ---------------------------------------------------------------------------------
// g with a count of its evaluations.
struct Counted {
  const LimitStateBatch& g;
  int dim;
  std::uint64_t evaluations = 0;
  void operator()(const double* u, std::size_t n, double* out) {
    if (n == 0) return;
    g(u, n, dim, out);
    evaluations += n;
  }
  double one(const double* u) {
    double out = 0.0;
    (*this)(u, 1, &out);
    return out;
  }
};

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}
double norm(const std::vector<double>& a) { return std::sqrt(dot(a, a)); }
bool all_finite(const std::vector<double>& a) {
  return std::all_of(a.begin(), a.end(), [](double x) { return std::isfinite(x); });
}

// grad g at u (g_u = g(u), needed by the forward form) by finite differences, one batch: central
// rows u + h e_i (i < dim) then u - h e_i; forward rows u + h e_i.
std::vector<double> fd_gradient(Counted& g, const std::vector<double>& u, double g_u,
                                FiniteDifference kind, double h) {
  const int dim = g.dim;
  const std::size_t d = static_cast<std::size_t>(dim);
  const std::size_t rows = kind == FiniteDifference::central ? 2 * d : d;
  std::vector<double> points(rows * d), values(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    std::copy(u.begin(), u.end(), points.begin() + static_cast<std::ptrdiff_t>(r * d));
    points[r * d + r % d] += r < d ? h : -h;
  }
  g(points.data(), rows, values.data());
  std::vector<double> grad(d);
  for (std::size_t i = 0; i < d; ++i) {
    grad[i] = kind == FiniteDifference::central ? (values[i] - values[d + i]) / (2.0 * h)
                                                : (values[i] - g_u) / h;
  }
  return grad;
}

// FORM's result fields from the design point, its g and gradient.
void finish_form(FormResult& r, std::vector<double> u, double g_u, std::vector<double> grad) {
  const double gn = norm(grad);
  r.design_point = std::move(u);
  r.g_at_design_point = g_u;
  r.alpha.assign(grad.size(), 0.0);
  r.importance_factors.assign(grad.size(), 0.0);
  if (gn > 0.0) {
    for (std::size_t i = 0; i < grad.size(); ++i) {
      r.alpha[i] = -grad[i] / gn;
      r.importance_factors[i] = r.alpha[i] * r.alpha[i];
    }
  }
  r.gradient = std::move(grad);
  // beta = |u*|, negative when the origin fails (g(0) < 0).
  r.beta = (r.g_at_origin < 0.0 ? -1.0 : 1.0) * norm(r.design_point);
  r.estimate = standard_normal_cdf(-r.beta);
}

void set_flat(FormResult& r, RareEventStatus status, std::string message) {
  r.status = status;
  r.message = std::move(message);
  r.beta = status == RareEventStatus::failure_everywhere ? -kInf : kInf;
  r.estimate = status == RareEventStatus::failure_everywhere ? 1.0 : 0.0;
}

FormResult form_hlrf(Counted& g, const FormParams& p, std::vector<double> u, double g_u, double g_scale) {
  FormResult r;
  const std::size_t d = u.size();
  for (int it = 0;; ++it) {
    r.iterations = it;
    std::vector<double> grad = fd_gradient(g, u, g_u, p.gradient, p.gradient_step);
    if (!all_finite(grad)) {
      r.status = RareEventStatus::not_finite;
      r.message = "the finite-difference gradient is not finite at iteration " + std::to_string(it);
      finish_form(r, u, g_u, std::move(grad));
      r.alpha.assign(d, 0.0);
      r.importance_factors.assign(d, 0.0);
      r.gradient.assign(d, 0.0);
      return r;
    }
    const double gn = norm(grad);
    if (!(gn > 0.0)) {
      if (g_u > 0.0) {
        set_flat(r, RareEventStatus::no_failure_region, "grad g = 0 where g > 0: no failure region found");
      } else if (g_u < 0.0) {
        set_flat(r, RareEventStatus::failure_everywhere, "grad g = 0 where g < 0: no safe region found");
      } else {
        r.status = RareEventStatus::not_finite;
        r.message = "grad g = 0 on the limit state";
      }
      r.design_point = u;
      r.g_at_design_point = g_u;
      r.alpha.assign(d, 0.0);
      r.importance_factors.assign(d, 0.0);
      r.gradient = grad;
      return r;
    }
    // Convergence: g(u) ~ 0 and u parallel to alpha = -grad / |grad| (FERUM's e1, e2).
    const double gu_dot = dot(grad, u);
    double perpendicular2 = 0.0;
    for (std::size_t i = 0; i < d; ++i) {
      const double along = -grad[i] / gn * (-gu_dot / gn);
      perpendicular2 += (u[i] - along) * (u[i] - along);
    }
    if (std::fabs(g_u) <= p.tolerance_g * g_scale && std::sqrt(perpendicular2) <= p.tolerance_u) {
      r.status = RareEventStatus::converged;
      finish_form(r, std::move(u), g_u, std::move(grad));
      return r;
    }
    if (it == p.max_iterations) {
      r.status = RareEventStatus::max_iterations;
      r.message = "HL-RF: " + std::to_string(it) + " iterations without meeting the tolerances";
      finish_form(r, std::move(u), g_u, std::move(grad));
      return r;
    }
    // HL-RF target (Rackwitz & Fiessler 1978): u' = [(grad . u - g) / |grad|^2] grad; d = u' - u.
    std::vector<double> dir(d);
    const double scale = (gu_dot - g_u) / (gn * gn);
    for (std::size_t i = 0; i < d; ++i) dir[i] = scale * grad[i] - u[i];
    // Merit m = |u|^2 / 2 + c |g| (Zhang & Der Kiureghian 1995, eq. 13), c > |u| / |grad|.
    const double c = p.merit_gamma * (norm(u) + 1.0) / gn;
    const double m0 = 0.5 * dot(u, u) + c * std::fabs(g_u);
    const double grad_dot_dir = dot(grad, dir);
    // Directional derivative of m along d (at g = 0 the one-sided derivative of |g|).
    const double dm = dot(u, dir) + c * (g_u > 0.0 ? grad_dot_dir : g_u < 0.0 ? -grad_dot_dir
                                                                               : std::fabs(grad_dot_dir));
    double lambda = 1.0;
    std::vector<double> trial(d), last_finite;
    double g_trial = 0.0, g_last_finite = 0.0;
    bool accepted = false;
    for (int k = 0; k < p.max_line_search; ++k, lambda *= p.backtrack) {
      for (std::size_t i = 0; i < d; ++i) trial[i] = u[i] + lambda * dir[i];
      g_trial = g.one(trial.data());
      if (!std::isfinite(g_trial)) continue;  // NaN / inf: a bad step, backtrack
      last_finite = trial;
      g_last_finite = g_trial;
      const double m = 0.5 * dot(trial, trial) + c * std::fabs(g_trial);
      if (m <= m0 + p.armijo_c * lambda * dm) {  // Armijo (1966)
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      if (last_finite.empty()) {
        r.status = RareEventStatus::not_finite;
        r.message = "g is not finite at every line-search trial of iteration " + std::to_string(it);
        finish_form(r, std::move(u), g_u, std::move(grad));
        return r;
      }
      // None passed Armijo: the smallest finite trial is taken (HL-RF's step, shortened).
    }
    u = std::move(last_finite);
    g_u = g_last_finite;
    if (norm(u) > p.max_beta) {
      set_flat(r, RareEventStatus::no_failure_region,
               "|u| > max_beta = " + std::to_string(p.max_beta) + ": no failure region within reach");
      r.iterations = it + 1;
      r.design_point = u;
      r.g_at_design_point = g_u;
      r.alpha.assign(d, 0.0);
      r.importance_factors.assign(d, 0.0);
      r.gradient.assign(d, 0.0);
      return r;
    }
  }
}

// --- SLSQP through NLopt ----------------------------------------------------------------------
struct NloptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};
using NloptHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, NloptDeleter>;

// min |u|^2 / 2 subject to the limit state, by NLopt: LD_SLSQP with g(u) = 0 and the
// finite-difference gradient, or LN_COBYLA (derivative-free) with g(u) <= 0. u: the start in,
// the final point out.
struct NloptFormState {
  Counted& g;
  const FormParams& p;
  double g_scale = 1.0;
  nlopt_opt opt = nullptr;
  std::exception_ptr error;
  int evaluations = 0;

  static double objective(unsigned n, const double* x, double* grad, void*) {
    double f = 0.0;
    for (unsigned i = 0; i < n; ++i) {
      f += 0.5 * x[i] * x[i];
      if (grad != nullptr) grad[i] = x[i];
    }
    return f;
  }
  // NLopt calls this from C: nothing unwinds through it (STYLE 14); an exception is stored, the
  // run stopped, and rethrown after nlopt_optimize returns.
  static double constraint(unsigned n, const double* x, double* grad, void* data) {
    auto* s = static_cast<NloptFormState*>(data);
    try {
      ++s->evaluations;
      const double g_u = s->g.one(x);
      if (s->p.method == FormMethod::cobyla) {
        // Not finite: a point COBYLA should not settle on; a large finite value (1000 times g's
        // scale: COBYLA's linear models stay finite) keeps it away. The final point is re-checked.
        return std::isfinite(g_u) ? g_u : 1e3 * s->g_scale;
      }
      if (grad != nullptr) {
        const std::vector<double> u(x, x + n);
        const std::vector<double> gr = fd_gradient(s->g, u, g_u, s->p.gradient, s->p.gradient_step);
        std::copy(gr.begin(), gr.end(), grad);
      }
      return g_u;
    } catch (...) {
      s->error = std::current_exception();
      nlopt_force_stop(s->opt);
      return 0.0;
    }
  }
};

struct NloptFormRun {
  nlopt_result code = NLOPT_SUCCESS;
  int evaluations = 0;  // constraint evaluations
};

NloptFormRun nlopt_design_point(Counted& g, const FormParams& p, std::vector<double>& u, double g_scale) {
  const bool cobyla = p.method == FormMethod::cobyla;
  const unsigned n = static_cast<unsigned>(u.size());
  NloptHandle opt(nlopt_create(cobyla ? NLOPT_LN_COBYLA : NLOPT_LD_SLSQP, n));
  NloptFormState state{g, p, g_scale, opt.get(), nullptr, 0};
  nlopt_set_min_objective(opt.get(), &NloptFormState::objective, nullptr);
  if (cobyla) {
    // c(u) = g(u) <= 0: the failure side of the limit state, its nearest point to the origin.
    nlopt_add_inequality_constraint(opt.get(), &NloptFormState::constraint, &state, p.tolerance_g * g_scale);
    nlopt_set_initial_step1(opt.get(), p.cobyla_initial_step);
    nlopt_set_xtol_abs1(opt.get(), p.cobyla_tolerance_u);
  } else {
    nlopt_add_equality_constraint(opt.get(), &NloptFormState::constraint, &state, p.tolerance_g * g_scale);
    nlopt_set_xtol_abs1(opt.get(), p.tolerance_u);
  }
  nlopt_set_ftol_abs(opt.get(), 0.0);
  nlopt_set_maxeval(opt.get(), 10 * p.max_iterations);
  double f = 0.0;
  const nlopt_result code = nlopt_optimize(opt.get(), u.data(), &f);
  if (state.error) std::rethrow_exception(state.error);
  return {code, state.evaluations};
}

FormResult form_slsqp(Counted& g, const FormParams& p, std::vector<double> u, double g_scale) {
  FormResult r;
  const auto [code, evaluations] = nlopt_design_point(g, p, u, g_scale);
  r.iterations = evaluations;
  const double g_u = g.one(u.data());
  std::vector<double> grad = fd_gradient(g, u, g_u, p.gradient, p.gradient_step);
  if (!std::isfinite(g_u) || !all_finite(grad)) {
    r.status = RareEventStatus::not_finite;
    r.message = "SLSQP: g or its gradient is not finite at the final point";
    grad.assign(u.size(), 0.0);
  } else if (!(norm(grad) > 0.0)) {
    set_flat(r, g_u > 0.0 ? RareEventStatus::no_failure_region : RareEventStatus::failure_everywhere,
             "SLSQP: grad g = 0 at the final point");
    r.design_point = u;
    r.g_at_design_point = g_u;
    r.alpha.assign(u.size(), 0.0);
    r.importance_factors.assign(u.size(), 0.0);
    r.gradient = grad;
    return r;
  } else if (code < 0) {
    r.status = RareEventStatus::optimizer_failed;
    r.message = "NLopt LD_SLSQP returned " + std::to_string(static_cast<int>(code));
  } else if (code == NLOPT_MAXEVAL_REACHED) {
    r.status = RareEventStatus::max_iterations;
    r.message = "SLSQP: maxeval = 10 max_iterations reached";
  } else if (!(std::fabs(g_u) <= std::max(1e-6, p.tolerance_g) * g_scale)) {
    // SLSQP stops on xtol; a point off the limit state is not a design point.
    r.status = RareEventStatus::max_iterations;
    r.message = "SLSQP stopped with |g(u)| = " + std::to_string(std::fabs(g_u)) + " off the limit state";
  } else {
    r.status = RareEventStatus::converged;
  }
  finish_form(r, std::move(u), g_u, std::move(grad));
  return r;
}

// --- COBYLA through NLopt (derivative-free) ----------------------------------------------------
// min |u|^2 / 2 s.t. g(u) <= 0 by linear approximations over a simplex (Powell 1994): no
// gradient of g is taken during the search, so it converges where g is step-like or kinked
// (a time-stepped simulation's margins) and HL-RF's finite differences are noise.
FormResult form_cobyla(Counted& g, const FormParams& p, std::vector<double> u, double g_scale) {
  FormResult r;
  const auto [code, evaluations] = nlopt_design_point(g, p, u, g_scale);
  r.iterations = evaluations;
  double g_u = g.one(u.data());
  const double tol = std::max(1e-6, p.tolerance_g) * g_scale;
  // On a step-like g COBYLA stops on its step size a stair short of the failure set (g > 0, one
  // stair). The ray from the origin through that point is followed out: doubling steps of the
  // initial size until g <= 0 (at most 4), then bisection to cobyla_tolerance_u; the design
  // point is the failing end.
  if (code > 0 && std::isfinite(g_u) && g_u > tol && norm(u) > 0.0) {
    const double r0 = norm(u);
    std::vector<double> dir(u.size()), trial(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) dir[i] = u[i] / r0;
    auto at = [&](double radius) {
      for (std::size_t i = 0; i < u.size(); ++i) trial[i] = radius * dir[i];
      return g.one(trial.data());
    };
    double safe = r0, fail = -1.0, g_fail = 0.0, step = p.cobyla_initial_step;
    for (int k = 0; k < 4 && fail < 0.0; ++k, step *= 2.0) {
      const double v = at(safe + step);
      if (std::isfinite(v) && v <= tol) {
        fail = safe + step;
        g_fail = v;
      } else {
        safe += step;
      }
    }
    if (fail > 0.0) {
      while (fail - safe > p.cobyla_tolerance_u) {
        const double mid = 0.5 * (safe + fail);
        const double v = at(mid);
        if (std::isfinite(v) && v <= tol) {
          fail = mid;
          g_fail = v;
        } else {
          safe = mid;
        }
      }
      for (std::size_t i = 0; i < u.size(); ++i) u[i] = fail * dir[i];
      g_u = g_fail;
    }
  }
  const double un = norm(u);
  // The gradient at u* for SORM and the report (finite differences; on a step-like g it is only
  // indicative); alpha from the design point itself, u* / |u*| (KKT: u* = -lambda grad g).
  std::vector<double> grad = fd_gradient(g, u, g_u, p.gradient, p.gradient_step);
  if (!std::isfinite(g_u)) {
    r.status = RareEventStatus::not_finite;
    r.message = "COBYLA: g is not finite at the final point";
  } else if (code < 0) {
    r.status = RareEventStatus::optimizer_failed;
    r.message = "NLopt LN_COBYLA returned " + std::to_string(static_cast<int>(code));
  } else if (g_u > tol) {
    // Stopped on the safe side, and the ray beyond failed nowhere within 15 initial steps.
    r.status = code == NLOPT_MAXEVAL_REACHED ? RareEventStatus::max_iterations
                                             : RareEventStatus::no_failure_region;
    r.message = "COBYLA stopped with g(u) = " + std::to_string(g_u) + " > 0 (" +
                (code == NLOPT_MAXEVAL_REACHED ? std::string("maxeval = 10 max_iterations reached")
                                               : std::string("no failure point found")) + ")";
  } else if (code == NLOPT_MAXEVAL_REACHED) {
    r.status = RareEventStatus::max_iterations;
    r.message = "COBYLA: maxeval = 10 max_iterations reached (the point is on the failure side)";
  } else {
    r.status = RareEventStatus::converged;
  }
  if (!all_finite(grad)) grad.assign(u.size(), 0.0);
  finish_form(r, u, g_u, std::move(grad));
  if (un > 0.0) {
    for (std::size_t i = 0; i < u.size(); ++i) {
      r.alpha[i] = u[i] / un;
      r.importance_factors[i] = r.alpha[i] * r.alpha[i];
    }
  }
  if (r.status == RareEventStatus::no_failure_region) {
    r.beta = kInf;
    r.estimate = 0.0;
  }
  return r;
}

void require(bool ok, const char* field, const std::string& message) {
  if (!ok) throw InputError(field, std::string(field) + " = " + message);
}

// Interval estimate +- z sd, lo floored at 0 (a probability).
Interval normal_interval(double estimate, double sd) {
  return {std::max(0.0, estimate - kZ95 * sd), estimate + kZ95 * sd};
}

// Au & Beck (2001) eq. (29)-(30): gamma = 2 sum_{k=1}^{Ns-1} (1 - k/Ns) rho(k), rho(k) = R(k)/R(0),
// R(k) = [1 / (N - k Nc)] sum_chains sum_{l < Ns-k} I_l I_{l+k} - p^2, R(0) = p (1 - p); the
// indicators of chain c are ind[c Ns + l].
double au_beck_gamma(const std::vector<unsigned char>& ind, std::size_t chains, std::size_t length, double p) {
  const double r0 = p * (1.0 - p);
  if (!(r0 > 0.0) || length < 2) return 0.0;
  const double n = static_cast<double>(chains * length);
  double gamma = 0.0;
  for (std::size_t k = 1; k < length; ++k) {
    std::uint64_t s = 0;
    for (std::size_t c = 0; c < chains; ++c) {
      for (std::size_t l = 0; l + k < length; ++l) s += ind[c * length + l] & ind[c * length + l + k];
    }
    const double rk = static_cast<double>(s) / (n - static_cast<double>(k * chains)) - p * p;
    gamma += 2.0 * (1.0 - static_cast<double>(k) / static_cast<double>(length)) * rk / r0;
  }
  return gamma;
}

// A sampled g: NaN counts as failure (see the header), as -inf so that it sorts first.
double failure_safe(double g, std::uint64_t& nan_count) {
  if (std::isnan(g)) {
    ++nan_count;
    return -kInf;
  }
  return g;
}

}  // namespace

const char* rare_event_status_name(RareEventStatus status) {
  switch (status) {
    case RareEventStatus::converged: return "converged";
    case RareEventStatus::max_iterations: return "max_iterations";
    case RareEventStatus::budget_exhausted: return "budget_exhausted";
    case RareEventStatus::no_failure_region: return "no_failure_region";
    case RareEventStatus::failure_everywhere: return "failure_everywhere";
    case RareEventStatus::no_failures_observed: return "no_failures_observed";
    case RareEventStatus::not_finite: return "not_finite";
    case RareEventStatus::curvature_singular: return "curvature_singular";
    case RareEventStatus::optimizer_failed: return "optimizer_failed";
  }
  return "unknown";
}

double standard_normal_cdf(double x) { return detail::normal_cdf(x); }
double standard_normal_pdf(double x) { return boost::math::pdf(detail::StdNormal(), x); }

// --- FORM -------------------------------------------------------------------------------------

void validate(const FormParams& p, int dim) {
  require(dim >= 1, "dim", std::to_string(dim) + ": must be >= 1");
  require(p.gradient_step > 0.0 && std::isfinite(p.gradient_step), "form.gradient_step",
          std::to_string(p.gradient_step) + ": must be > 0");
  require(p.max_iterations >= 1, "form.max_iterations", std::to_string(p.max_iterations) + ": must be >= 1");
  require(p.tolerance_g > 0.0, "form.tolerance_g", std::to_string(p.tolerance_g) + ": must be > 0");
  require(p.tolerance_u > 0.0, "form.tolerance_u", std::to_string(p.tolerance_u) + ": must be > 0");
  require(p.merit_gamma > 1.0, "form.merit_gamma", std::to_string(p.merit_gamma) + ": must be > 1");
  require(p.armijo_c > 0.0 && p.armijo_c < 1.0, "form.armijo_c", std::to_string(p.armijo_c) + ": must be in (0, 1)");
  require(p.backtrack > 0.0 && p.backtrack < 1.0, "form.backtrack", std::to_string(p.backtrack) + ": must be in (0, 1)");
  require(p.max_line_search >= 1, "form.max_line_search", std::to_string(p.max_line_search) + ": must be >= 1");
  require(p.cobyla_initial_step > 0.0 && p.cobyla_initial_step <= 10.0, "form.cobyla_initial_step",
          std::to_string(p.cobyla_initial_step) + ": must be in (0, 10]");
  require(p.cobyla_tolerance_u > 0.0 && p.cobyla_tolerance_u < p.cobyla_initial_step,
          "form.cobyla_tolerance_u",
          std::to_string(p.cobyla_tolerance_u) + ": must be in (0, cobyla_initial_step)");
  require(p.max_beta > 0.0, "form.max_beta", std::to_string(p.max_beta) + ": must be > 0");
  require(p.start.empty() || p.start.size() == static_cast<std::size_t>(dim), "form.start",
          std::to_string(p.start.size()) + " values: must be empty or dim = " + std::to_string(dim));
  require(all_finite(p.start), "form.start", "not finite");
}

FormResult form(const LimitStateBatch& g_batch, int dim, const FormParams& p) {
  validate(p, dim);
  Counted g{g_batch, dim};
  const std::size_t d = static_cast<std::size_t>(dim);
  std::vector<double> u = p.start.empty() ? std::vector<double>(d, 0.0) : p.start;
  const double g_start = g.one(u.data());
  const bool at_origin = norm(u) == 0.0;
  const std::vector<double> origin(d, 0.0);
  const double g_origin = at_origin ? g_start : g.one(origin.data());
  FormResult r;
  if (!std::isfinite(g_start) || !std::isfinite(g_origin)) {
    r.status = RareEventStatus::not_finite;
    r.message = "g is not finite at the start point or the origin";
    r.design_point = u;
    r.alpha.assign(d, 0.0);
    r.importance_factors.assign(d, 0.0);
    r.gradient.assign(d, 0.0);
    r.beta = 0.0;
    r.estimate = 0.5;
  } else {
    // Tolerance on g relative to its value at the start (1 when that is 0).
    const double g_scale = g_start != 0.0 ? std::fabs(g_start) : 1.0;
    switch (p.method) {
      case FormMethod::hlrf: r = form_hlrf(g, p, u, g_start, g_scale); break;
      case FormMethod::slsqp: r = form_slsqp(g, p, u, g_scale); break;
      case FormMethod::cobyla: r = form_cobyla(g, p, u, g_scale); break;
    }
    r.g_at_origin = g_origin;
    if (std::isfinite(r.beta) && !r.design_point.empty()) {
      r.beta = (g_origin < 0.0 ? -1.0 : 1.0) * norm(r.design_point);
      r.estimate = standard_normal_cdf(-r.beta);
    }
  }
  r.evaluations = g.evaluations;
  r.ci95 = {r.estimate, r.estimate};
  r.cov = 0.0;
  return r;
}

// --- SORM -------------------------------------------------------------------------------------

void validate(const SormParams& p, int dim) {
  validate(p.form, dim);
  require(p.hessian_step > 0.0 && std::isfinite(p.hessian_step), "sorm.hessian_step",
          std::to_string(p.hessian_step) + ": must be > 0");
}

SormFormulas sorm_formulas(double beta, std::span<const double> kappa) {
  SormFormulas f;
  const double pf = standard_normal_cdf(-beta);
  f.breitung = f.hohenbichler_rackwitz = f.tvedt = pf;
  // psi = phi(beta) / Phi(-beta), the mean of -u_n beyond the plane (Hohenbichler & Rackwitz 1988).
  const double psi = pf > 0.0 ? standard_normal_pdf(beta) / pf : beta;
  double b = 1.0, hr = 1.0, b1 = 1.0;
  std::complex<double> bi(1.0, 0.0);
  for (const double k : kappa) {
    const double fb = 1.0 + beta * k, fhr = 1.0 + psi * k, fb1 = 1.0 + (beta + 1.0) * k;
    if (!(fb > 0.0) || !(fhr > 0.0) || !(fb1 > 0.0)) {
      f.status = RareEventStatus::curvature_singular;
      return f;
    }
    b /= std::sqrt(fb);
    hr /= std::sqrt(fhr);
    b1 /= std::sqrt(fb1);
    bi /= std::sqrt(std::complex<double>(1.0 + beta * k, k));  // principal root of 1 + (beta + i) k
  }
  // Breitung (1984): P = Phi(-beta) prod (1 + beta kappa_i)^-1/2.
  f.breitung = pf * b;
  f.hohenbichler_rackwitz = pf * hr;
  // Tvedt (1990): A1 = Breitung; A2 = [beta Phi(-beta) - phi(beta)] (prod(1 + beta k)^-1/2 -
  // prod(1 + (beta + 1) k)^-1/2); A3 = (beta + 1) [beta Phi(-beta) - phi(beta)] (prod(1 + beta k)^-1/2
  // - Re prod(1 + (beta + i) k)^-1/2).
  const double t = beta * pf - standard_normal_pdf(beta);
  f.tvedt = f.breitung + t * (b - b1) + (beta + 1.0) * t * (b - bi.real());
  if (!(f.tvedt >= 0.0)) f.status = RareEventStatus::curvature_singular;  // outside its range
  return f;
}

SormResult sorm(const LimitStateBatch& g, int dim, const SormParams& p) {
  validate(p, dim);
  return sorm(g, dim, form(g, dim, p.form), p);
}

SormResult sorm(const LimitStateBatch& g_batch, int dim, const FormResult& fr, const SormParams& p) {
  validate(p, dim);
  SormResult r;
  r.form = fr;
  r.evaluations = fr.evaluations;
  r.estimate = r.breitung = r.hohenbichler_rackwitz = r.tvedt = fr.estimate;
  r.ci95 = {r.estimate, r.estimate};
  const std::size_t d = static_cast<std::size_t>(dim);
  if (fr.status != RareEventStatus::converged && fr.status != RareEventStatus::max_iterations) {
    r.status = fr.status;
    r.message = "FORM: " + fr.message;
    return r;
  }
  if (fr.design_point.size() != d) {
    throw InputError("form_result", "form_result.design_point has " + std::to_string(fr.design_point.size()) +
                                        " values: must be dim = " + std::to_string(dim));
  }
  r.status = fr.status;
  r.message = fr.message;
  Counted g{g_batch, dim};
  const double h = p.hessian_step;
  // The stencil, one batch: rows 2i, 2i + 1 = u +- h e_i; then per pair i < j the four (+-, +-).
  const std::size_t pairs = d * (d - 1) / 2, rows = 2 * d + 4 * pairs;
  std::vector<double> pts(rows * d), val(rows);
  for (std::size_t r0 = 0; r0 < rows; ++r0) {
    std::copy(fr.design_point.begin(), fr.design_point.end(), pts.begin() + static_cast<std::ptrdiff_t>(r0 * d));
  }
  for (std::size_t i = 0; i < d; ++i) {
    pts[(2 * i) * d + i] += h;
    pts[(2 * i + 1) * d + i] -= h;
  }
  std::size_t row = 2 * d;
  for (std::size_t i = 0; i < d; ++i) {
    for (std::size_t j = i + 1; j < d; ++j) {
      for (int s = 0; s < 4; ++s, ++row) {
        pts[row * d + i] += (s < 2 ? h : -h);
        pts[row * d + j] += (s % 2 == 0 ? h : -h);
      }
    }
  }
  g(pts.data(), rows, val.data());
  r.evaluations += g.evaluations;
  Eigen::MatrixXd hess(dim, dim);
  const double g0 = fr.g_at_design_point;
  for (std::size_t i = 0; i < d; ++i) {
    hess(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) = (val[2 * i] - 2.0 * g0 + val[2 * i + 1]) / (h * h);
  }
  row = 2 * d;
  for (std::size_t i = 0; i < d; ++i) {
    for (std::size_t j = i + 1; j < d; ++j, row += 4) {
      const double hij = (val[row] - val[row + 1] - val[row + 2] + val[row + 3]) / (4.0 * h * h);
      hess(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = hij;
      hess(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = hij;
    }
  }
  if (!hess.allFinite()) {
    r.status = RareEventStatus::not_finite;
    r.message = "the finite-difference Hessian is not finite at the design point";
    return r;
  }
  if (dim == 1) return r;  // a point, no curvature: SORM = FORM
  // Rotation: a Householder reflection Q = I - 2 w w^T / w.w with Q e_n = +-alpha (w = e_n -+ alpha,
  // the sign that avoids cancellation); its first n - 1 columns span the tangent plane.
  const Eigen::Index n = dim;
  Eigen::VectorXd alpha(n), w(n);
  for (Eigen::Index i = 0; i < n; ++i) alpha(i) = fr.alpha[static_cast<std::size_t>(i)];
  w = alpha;
  if (alpha(n - 1) >= 0.0) {
    w(n - 1) += 1.0;
  } else {
    w = -w;
    w(n - 1) += 1.0;
  }
  const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(n, n) - 2.0 * w * w.transpose() / w.squaredNorm();
  const Eigen::MatrixXd tangent = q.leftCols(n - 1);
  // kappa_i = eig(Q_t^T H Q_t) / |grad g| (e.g. Der Kiureghian, in Engineering Design Reliability
  // Handbook, ch. 14, eq. 14.27 with the rotated Hessian's (n-1) x (n-1) block).
  const Eigen::MatrixXd block = tangent.transpose() * hess * tangent / norm(fr.gradient);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (block + block.transpose()));
  r.curvatures.resize(d - 1);
  for (std::size_t i = 0; i + 1 < d; ++i) r.curvatures[i] = eig.eigenvalues()(static_cast<Eigen::Index>(i));
  const SormFormulas f = sorm_formulas(fr.beta, r.curvatures);
  r.breitung = f.breitung;
  r.hohenbichler_rackwitz = f.hohenbichler_rackwitz;
  r.tvedt = f.tvedt;
  if (f.status == RareEventStatus::curvature_singular) {
    r.status = f.status;
    r.message = "1 + beta kappa_i <= 0 for a curvature (or Tvedt's value < 0): FORM's value reported";
    r.estimate = fr.estimate;
  } else {
    r.estimate = f.tvedt;
  }
  r.ci95 = {r.estimate, r.estimate};
  return r;
}

// --- Importance sampling ------------------------------------------------------------------------

void validate(const ImportanceSamplingParams& p) {
  require(p.stream < kMaxStream, "importance_sampling.stream", std::to_string(p.stream) + ": must be < 2^20");
  require(p.target_cov >= 0.0, "importance_sampling.target_cov", std::to_string(p.target_cov) + ": must be >= 0");
  require(p.max_evaluations >= 2, "importance_sampling.max_evaluations",
          std::to_string(p.max_evaluations) + ": must be >= 2");
  require(p.batch_size >= 1, "importance_sampling.batch_size", "0: must be >= 1");
  require(p.defensive_fraction >= 0.0 && p.defensive_fraction < 1.0, "importance_sampling.defensive_fraction",
          std::to_string(p.defensive_fraction) + ": must be in [0, 1)");
}

ImportanceSamplingResult importance_sampling(const LimitStateBatch& g_batch, int dim,
                                             std::span<const double> center,
                                             const ImportanceSamplingParams& p) {
  validate(p);
  require(dim >= 1, "dim", std::to_string(dim) + ": must be >= 1");
  const std::size_t d = static_cast<std::size_t>(dim);
  require(center.size() == d, "importance_sampling.center",
          std::to_string(center.size()) + " values: must be dim = " + std::to_string(dim));
  require(std::all_of(center.begin(), center.end(), [](double c) { return std::isfinite(c); }),
          "importance_sampling.center", "not finite");
  Counted g{g_batch, dim};
  const Key key = key_of(p.seed);
  const std::uint32_t tag = tag_of(Kind::importance, 0, p.stream);
  double cc = 0.0;
  for (const double c : center) cc += c * c;
  const double lambda = p.defensive_fraction;
  ImportanceSamplingResult r;
  double sum = 0.0, sum2 = 0.0;
  std::uint64_t n = 0;
  bool reached = false;
  std::vector<double> z, pts, val;
  std::vector<unsigned char> prior;
  while (n < p.max_evaluations && !reached) {
    const std::size_t m = static_cast<std::size_t>(std::min(p.batch_size, p.max_evaluations - n));
    z.resize(m * d);
    pts.resize(m * d);
    val.resize(m);
    prior.resize(m);
    for (std::size_t j = 0; j < m; ++j) {
      standard_normals(key, n + j, tag, dim, &z[j * d]);
      // The mixture component: N(0, I) when a uniform of its own counter (pair index 2^32 - 1,
      // which no dimension uses) is below lambda.
      bool from_prior = false;
      if (lambda > 0.0) {
        const std::uint64_t index = n + j;
        const Philox4x32Block w = words(key, static_cast<std::uint32_t>(index),
                                        static_cast<std::uint32_t>(index >> 32), 0xffffffffu, tag);
        from_prior = philox_unit53(w.w0, w.w1) < lambda;
      }
      prior[j] = from_prior ? 1 : 0;
      for (std::size_t i = 0; i < d; ++i) pts[j * d + i] = (from_prior ? 0.0 : center[i]) + z[j * d + i];
    }
    g(pts.data(), m, val.data());
    // In sample order, so that the sums do not depend on the batching.
    for (std::size_t j = 0; j < m; ++j) {
      if (!(failure_safe(val[j], r.nan_evaluations) < 0.0)) continue;
      // lambda = 0: w = phi(u) / phi(u - c) = exp(-u.c + |c|^2 / 2) = exp(-z.c - |c|^2 / 2)
      // with u = c + z. Otherwise w = 1 / (lambda + (1 - lambda) exp(u.c - |c|^2 / 2)) (an
      // overflow of the exponential gives w = 0, its limit).
      double zc = 0.0;
      for (std::size_t i = 0; i < d; ++i) zc += z[j * d + i] * center[i];
      const double uc = prior[j] ? zc : zc + cc;
      const double wgt = lambda > 0.0 ? 1.0 / (lambda + (1.0 - lambda) * std::exp(uc - 0.5 * cc))
                                      : std::exp(-zc - 0.5 * cc);
      sum += wgt;
      sum2 += wgt * wgt;
      ++r.failures;
    }
    n += m;
    const double nd = static_cast<double>(n);
    r.estimate = sum / nd;
    // Variance of the mean: s^2 / n, s^2 = (sum y^2 - n ybar^2) / (n - 1).
    const double s2 = n > 1 ? std::max(0.0, (sum2 - nd * r.estimate * r.estimate) / (nd - 1.0)) : 0.0;
    const double sd = std::sqrt(s2 / nd);
    r.cov = r.estimate > 0.0 ? sd / r.estimate : kInf;
    r.ci95 = normal_interval(r.estimate, sd);
    reached = p.target_cov > 0.0 && r.failures >= p.min_failures && r.cov <= p.target_cov;
  }
  r.evaluations = g.evaluations;
  if (r.failures == 0) {
    r.status = RareEventStatus::no_failures_observed;
    r.message = "no failure among " + std::to_string(n) + " samples";
    r.ci95 = {0.0, 0.0};
  } else if (reached || p.target_cov == 0.0) {
    r.status = RareEventStatus::converged;
  } else {
    r.status = RareEventStatus::budget_exhausted;
    r.message = "max_evaluations reached at cov " + std::to_string(r.cov);
  }
  return r;
}

// --- Subset simulation ------------------------------------------------------------------------

void validate(const SubsetParams& p) {
  require(p.stream < kMaxStream, "subset.stream", std::to_string(p.stream) + ": must be < 2^20");
  require(p.p0 > 0.0 && p.p0 < 1.0, "subset.p0", std::to_string(p.p0) + ": must be in (0, 1)");
  require(p.samples_per_level >= 2, "subset.samples_per_level", std::to_string(p.samples_per_level) + ": must be >= 2");
  const double chains = static_cast<double>(p.samples_per_level) * p.p0;
  const auto nc = static_cast<std::uint64_t>(std::llround(chains));
  require(nc >= 1 && std::fabs(chains - static_cast<double>(nc)) < 1e-9 * chains && p.samples_per_level % nc == 0 &&
              nc < p.samples_per_level,
          "subset.samples_per_level",
          std::to_string(p.samples_per_level) + ": N p0 must be an integer >= 1 that divides N (p0 = " +
              std::to_string(p.p0) + ")");
  require(p.max_levels >= 1 && p.max_levels <= kMaxLevels, "subset.max_levels",
          std::to_string(p.max_levels) + ": must be in [1, 255]");
  require(p.proposal_std > 0.0 && std::isfinite(p.proposal_std), "subset.proposal_std",
          std::to_string(p.proposal_std) + ": must be > 0");
}

SubsetResult subset_simulation(const LimitStateBatch& g_batch, int dim, const SubsetParams& p) {
  validate(p);
  require(dim >= 1, "dim", std::to_string(dim) + ": must be >= 1");
  const std::size_t d = static_cast<std::size_t>(dim);
  const std::size_t N = static_cast<std::size_t>(p.samples_per_level);
  const std::size_t Nc = static_cast<std::size_t>(std::llround(static_cast<double>(N) * p.p0));
  const std::size_t Ns = N / Nc;  // states per chain (the seed included)
  const double nd = static_cast<double>(N);
  Counted g{g_batch, dim};
  const Key key = key_of(p.seed);
  SubsetResult r;
  // Level 0: N independent samples.
  std::vector<double> u(N * d), gv(N);
  const std::uint32_t tag0 = tag_of(Kind::subset_level0, 0, p.stream);
  for (std::size_t i = 0; i < N; ++i) standard_normals(key, i, tag0, dim, &u[i * d]);
  g(u.data(), N, gv.data());
  for (double& x : gv) x = failure_safe(x, r.nan_evaluations);
  double estimate = 1.0, cov2 = 0.0, cov_sum = 0.0;
  std::vector<std::size_t> order(N);
  std::vector<unsigned char> ind(N);
  double acceptance = 1.0;  // of the chains that made the current level (level 0: none)
  for (int level = 0;; ++level) {
    SubsetLevel lv;
    lv.acceptance = acceptance;
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return gv[a] < gv[b] || (gv[a] == gv[b] && a < b);
    });
    std::size_t failures = 0;
    for (std::size_t i = 0; i < N; ++i) failures += gv[i] < 0.0 ? 1 : 0;
    const bool last = failures >= Nc || level + 1 == p.max_levels;
    double threshold = 0.0;
    if (!last) {
      // b = the p0 quantile, midway between the Nc-th and (Nc+1)-th smallest g (Au & Beck 2001, sec. 4).
      threshold = 0.5 * (gv[order[Nc - 1]] + gv[order[Nc]]);
      const double previous = r.levels.empty() ? kInf : r.levels.back().threshold;
      if (!(threshold < previous)) {
        lv.threshold = threshold;
        r.levels.push_back(lv);
        r.status = RareEventStatus::no_failures_observed;
        r.message = "the thresholds stopped decreasing at level " + std::to_string(level) + " (b = " +
                    std::to_string(threshold) + "): no failure region found";
        estimate = 0.0;
        break;
      }
    }
    // The level's conditional probability and the indicator of the next event on its samples.
    std::size_t hits = 0;
    for (std::size_t i = 0; i < N; ++i) {
      ind[i] = last ? (gv[i] < 0.0) : (gv[i] <= threshold);
      hits += ind[i];
    }
    lv.threshold = threshold;
    lv.probability = last ? static_cast<double>(failures) / nd : static_cast<double>(Nc) / nd;
    // Au & Beck (2001) eq. (28): delta_i^2 = (1 - p_i) / (p_i N) (1 + gamma_i); gamma_0 = 0
    // (independent samples); at levels >= 1 the samples are Nc chains of Ns states.
    lv.gamma = level == 0 ? 0.0 : au_beck_gamma(ind, Nc, Ns, static_cast<double>(hits) / nd);
    lv.cov = lv.probability > 0.0 ? std::sqrt((1.0 - lv.probability) / (lv.probability * nd) * (1.0 + lv.gamma)) : kInf;
    r.levels.push_back(lv);
    estimate *= lv.probability;
    if (last) {
      if (failures == 0) {
        r.status = RareEventStatus::no_failures_observed;
        r.message = "max_levels = " + std::to_string(p.max_levels) + " reached with no failure";
      } else if (failures < Nc) {
        r.status = RareEventStatus::budget_exhausted;
        r.message = "max_levels = " + std::to_string(p.max_levels) + " reached before the threshold 0";
        cov2 += lv.cov * lv.cov;
        cov_sum += lv.cov;
      } else {
        r.status = RareEventStatus::converged;
        cov2 += lv.cov * lv.cov;
        cov_sum += lv.cov;
      }
      break;
    }
    cov2 += lv.cov * lv.cov;
    cov_sum += lv.cov;
    // Level + 1: Nc chains of Ns states from the Nc smallest g (seeds in sorted order), by
    // modified Metropolis (Au & Beck 2001, sec. 3), all chains' candidates of a step in one batch.
    std::vector<double> un(N * d), gn(N);
    std::vector<double> x(Nc * d), gx(Nc), cand(Nc * d), gc(Nc);
    for (std::size_t c = 0; c < Nc; ++c) {
      std::copy_n(&u[order[c] * d], d, &x[c * d]);
      gx[c] = gv[order[c]];
      std::copy_n(&x[c * d], d, &un[c * Ns * d]);
      gn[c * Ns] = gx[c];
    }
    const std::uint32_t tag = tag_of(Kind::subset_move, level + 1, p.stream);
    std::vector<std::size_t> moved;
    std::vector<double> batch;
    std::uint64_t accepted = 0, proposed = 0;
    for (std::size_t s = 1; s < Ns; ++s) {
      moved.clear();
      batch.clear();
      for (std::size_t c = 0; c < Nc; ++c) {
        bool any = false;
        for (std::size_t j = 0; j < d; ++j) {
          // Counter (chain, step, component, tag): one normal for the candidate, one uniform for
          // its acceptance with ratio phi(xi) / phi(x_j).
          const Philox4x32Block w = words(key, static_cast<std::uint32_t>(c), static_cast<std::uint32_t>(s),
                                          static_cast<std::uint32_t>(j), tag);
          const double xj = x[c * d + j];
          const double xi = xj + p.proposal_std * vm::inverse_normal_one(open_unit(w.w0, w.w1));
          const double ratio = std::exp(-0.5 * (xi * xi - xj * xj));
          const bool take = open_unit(w.w2, w.w3) < ratio;
          cand[c * d + j] = take ? xi : xj;
          any = any || take;
        }
        ++proposed;
        if (any) {
          moved.push_back(c);
          batch.insert(batch.end(), &cand[c * d], &cand[c * d] + d);
        }
      }
      g(batch.data(), moved.size(), gc.data());
      for (std::size_t k = 0; k < moved.size(); ++k) {
        const std::size_t c = moved[k];
        const double gk = failure_safe(gc[k], r.nan_evaluations);
        if (gk <= threshold) {  // in F_{level+1}: the move is accepted
          std::copy_n(&cand[c * d], d, &x[c * d]);
          gx[c] = gk;
          ++accepted;
        }
      }
      for (std::size_t c = 0; c < Nc; ++c) {
        std::copy_n(&x[c * d], d, &un[(c * Ns + s) * d]);
        gn[c * Ns + s] = gx[c];
      }
    }
    u.swap(un);
    gv.swap(gn);
    acceptance = proposed > 0 ? static_cast<double>(accepted) / static_cast<double>(proposed) : 0.0;
  }
  r.evaluations = g.evaluations;
  r.estimate = estimate;
  r.cov = estimate > 0.0 ? std::sqrt(cov2) : kInf;
  r.cov_upper = estimate > 0.0 ? cov_sum : kInf;
  r.ci95 = estimate > 0.0 ? normal_interval(estimate, estimate * r.cov) : Interval{0.0, 0.0};
  return r;
}

SubsetRepeatedResult subset_simulation_repeated(const LimitStateBatch& g, int dim, const SubsetParams& params,
                                                int repetitions) {
  require(repetitions >= 2, "subset.repetitions", std::to_string(repetitions) + ": must be >= 2");
  SubsetRepeatedResult r;
  double sum = 0.0, sum_cov = 0.0, sum_cov_upper = 0.0;
  for (int k = 0; k < repetitions; ++k) {
    SubsetParams pk = params;
    pk.stream = params.stream + static_cast<std::uint64_t>(k);
    r.runs.push_back(subset_simulation(g, dim, pk));
    const SubsetResult& run = r.runs.back();
    r.evaluations += run.evaluations;
    sum += run.estimate;
    sum_cov += std::isfinite(run.cov) ? run.cov : 0.0;
    sum_cov_upper += std::isfinite(run.cov_upper) ? run.cov_upper : 0.0;
    if (run.status != RareEventStatus::converged && r.status == RareEventStatus::converged) {
      r.status = run.status;
      r.message = "run " + std::to_string(k) + ": " + run.message;
    }
  }
  const double nr = static_cast<double>(repetitions);
  r.estimate = sum / nr;
  double ss = 0.0;
  for (const SubsetResult& run : r.runs) ss += (run.estimate - r.estimate) * (run.estimate - r.estimate);
  const double s = std::sqrt(ss / (nr - 1.0));
  // Student t interval of the mean: mean +- t_{0.975, R-1} s / sqrt(R).
  const boost::math::students_t t_dist(nr - 1.0);
  const double t = boost::math::quantile(t_dist, 0.975);
  r.ci95 = {std::max(0.0, r.estimate - t * s / std::sqrt(nr)), r.estimate + t * s / std::sqrt(nr)};
  r.cov = r.estimate > 0.0 ? s / (std::sqrt(nr) * r.estimate) : kInf;
  r.spread_cov = r.estimate > 0.0 ? s / r.estimate : kInf;
  r.mean_reported_cov = sum_cov / nr;
  r.mean_reported_cov_upper = sum_cov_upper / nr;
  return r;
}

// --- Plain Monte Carlo ------------------------------------------------------------------------

void validate(const MonteCarloParams& p) {
  require(p.stream < kMaxStream, "monte_carlo.stream", std::to_string(p.stream) + ": must be < 2^20");
  require(p.samples >= 1, "monte_carlo.samples", "0: must be >= 1");
  require(p.batch_size >= 1, "monte_carlo.batch_size", "0: must be >= 1");
}

MonteCarloResult monte_carlo(const LimitStateBatch& g_batch, int dim, const MonteCarloParams& p) {
  validate(p);
  require(dim >= 1, "dim", std::to_string(dim) + ": must be >= 1");
  const std::size_t d = static_cast<std::size_t>(dim);
  Counted g{g_batch, dim};
  const Key key = key_of(p.seed);
  const std::uint32_t tag = tag_of(Kind::monte_carlo, 0, p.stream);
  MonteCarloResult r;
  std::vector<double> pts, val;
  for (std::uint64_t n = 0; n < p.samples;) {
    const std::size_t m = static_cast<std::size_t>(std::min(p.batch_size, p.samples - n));
    pts.resize(m * d);
    val.resize(m);
    for (std::size_t j = 0; j < m; ++j) standard_normals(key, n + j, tag, dim, &pts[j * d]);
    g(pts.data(), m, val.data());
    for (std::size_t j = 0; j < m; ++j) r.failures += failure_safe(val[j], r.nan_evaluations) < 0.0 ? 1 : 0;
    n += m;
  }
  r.evaluations = g.evaluations;
  const double nd = static_cast<double>(p.samples);
  r.estimate = static_cast<double>(r.failures) / nd;
  r.ci95 = wilson_interval(r.failures, p.samples);
  // CoV of k / N: sqrt((1 - p) / (p N)).
  r.cov = r.failures > 0 ? std::sqrt((1.0 - r.estimate) / (r.estimate * nd)) : kInf;
  if (r.failures == 0) {
    r.status = RareEventStatus::no_failures_observed;
    r.message = "no failure among " + std::to_string(p.samples) + " samples";
  }
  return r;
}

double monte_carlo_samples_for_cov(double p, double cov) {
  require(p > 0.0 && p <= 1.0, "p", std::to_string(p) + ": must be in (0, 1]");
  require(cov > 0.0, "cov", std::to_string(cov) + ": must be > 0");
  return (1.0 - p) / (p * cov * cov);  // from cov^2 = (1 - p) / (p N)
}

}  // namespace h2vtol
