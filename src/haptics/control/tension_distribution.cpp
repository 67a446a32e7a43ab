// Bounded least-squares tension distribution by a primal active-set method.
#include "videt/haptics/control/tension_distribution.hpp"

#include <algorithm>
#include <cmath>

namespace videt::haptics {
namespace {

enum class Bound : unsigned char { free, lower, upper };

// Solves A x = b for the symmetric positive definite n×n block of `a` picked by `index`
// (Cholesky; n ≤ kMaxWires). Returns false if A is not numerically positive definite.
bool solve_spd(const double (&a)[kMaxWires][kMaxWires], const int* index, int n, const double* b, double* x) {
    double l[kMaxWires][kMaxWires];
    for (int r = 0; r < n; ++r) {
        for (int c = 0; c <= r; ++c) {
            double s = a[index[r]][index[c]];
            for (int k = 0; k < c; ++k) s -= l[r][k] * l[c][k];
            if (r == c) {
                if (!(s > 1e-300)) return false;
                l[r][r] = std::sqrt(s);
            } else {
                l[r][c] = s / l[c][c];
            }
        }
    }
    double y[kMaxWires];
    for (int r = 0; r < n; ++r) {
        double s = b[r];
        for (int k = 0; k < r; ++k) s -= l[r][k] * y[k];
        y[r] = s / l[r][r];
    }
    for (int r = n - 1; r >= 0; --r) {
        double s = y[r];
        for (int k = r + 1; k < n; ++k) s -= l[k][r] * x[k];
        x[r] = s / l[r][r];
    }
    return true;
}

}  // namespace

TensionDistributor::TensionDistributor(int wire_count, double tension_min_n, double tension_max_n, double regularisation,
                                       double clip_tolerance_n)
    : wire_count_(std::clamp(wire_count, 1, kMaxWires)), t_min_(tension_min_n), t_max_(tension_max_n),
      lambda_(regularisation), clip_tol_(clip_tolerance_n) {}

void TensionDistributor::solve(const WireDirections& directions, const Vec3& force_n, TensionSolution& out) const {
    const int n = wire_count_;
    out.tension_n.fill(0.0);
    bool finite = force_n.allFinite();
    for (int k = 0; k < n && finite; ++k) finite = directions.col(k).allFinite();
    if (!finite) {
        for (int k = 0; k < n; ++k) out.tension_n[k] = t_min_;
        out.force_n = Vec3::Zero();
        for (int k = 0; k < n && directions.col(k).allFinite(); ++k) out.force_n += t_min_ * directions.col(k);
        out.residual_n = 0.0;
        out.clipped = true;
        return;
    }
    // Normal equations: H = UᵀU + λI, g = Uᵀf; minimise ½tᵀHt − gᵀt on the box.
    double h[kMaxWires][kMaxWires];
    double g[kMaxWires];
    for (int r = 0; r < n; ++r) {
        for (int c = 0; c < n; ++c) h[r][c] = directions.col(r).dot(directions.col(c));
        h[r][r] += lambda_;
        g[r] = directions.col(r).dot(force_n);
    }
    double t[kMaxWires];
    Bound state[kMaxWires];
    for (int k = 0; k < n; ++k) {
        t[k] = t_min_;
        state[k] = Bound::lower;
    }
    // Each pass either frees one bound variable (strictly lowering the objective) or fixes a
    // free one at the bound it runs into; a convex problem ends within a few passes. The cap is
    // a guard only: t stays feasible throughout, so even a capped run returns valid tensions.
    const int max_passes = 8 * n + 16;
    for (int pass = 0; pass < max_passes; ++pass) {
        int free_index[kMaxWires];
        int nf = 0;
        for (int k = 0; k < n; ++k)
            if (state[k] == Bound::free) free_index[nf++] = k;
        double target[kMaxWires];
        bool inside = true;
        if (nf > 0) {
            double rhs[kMaxWires];
            for (int a = 0; a < nf; ++a) {
                const int r = free_index[a];
                double s = g[r];
                for (int c = 0; c < n; ++c)
                    if (state[c] != Bound::free) s -= h[r][c] * t[c];
                rhs[a] = s;
            }
            if (!solve_spd(h, free_index, nf, rhs, target)) break;
            for (int a = 0; a < nf; ++a) inside = inside && target[a] >= t_min_ && target[a] <= t_max_;
        }
        if (inside) {
            for (int a = 0; a < nf; ++a) t[free_index[a]] = target[a];
            // KKT: the gradient Ht − g must push every bound variable against its bound.
            int worst = -1;
            double worst_violation = 1e-12;
            for (int k = 0; k < n; ++k) {
                if (state[k] == Bound::free) continue;
                double grad = -g[k];
                for (int c = 0; c < n; ++c) grad += h[k][c] * t[c];
                const double violation = state[k] == Bound::lower ? -grad : grad;
                if (violation > worst_violation) {
                    worst_violation = violation;
                    worst = k;
                }
            }
            if (worst < 0) break;  // optimal
            state[worst] = Bound::free;
            continue;
        }
        // Step from t toward the target until the first free variable meets a bound.
        double step = 1.0;
        int blocking = -1;
        Bound blocking_bound = Bound::lower;
        for (int a = 0; a < nf; ++a) {
            const int k = free_index[a];
            const double delta = target[a] - t[k];
            if (target[a] < t_min_ && delta < 0.0) {
                const double s = (t_min_ - t[k]) / delta;
                if (s < step) { step = s; blocking = k; blocking_bound = Bound::lower; }
            } else if (target[a] > t_max_ && delta > 0.0) {
                const double s = (t_max_ - t[k]) / delta;
                if (s < step) { step = s; blocking = k; blocking_bound = Bound::upper; }
            }
        }
        step = std::max(step, 0.0);
        for (int a = 0; a < nf; ++a) t[free_index[a]] += step * (target[a] - t[free_index[a]]);
        if (blocking >= 0) {
            state[blocking] = blocking_bound;
            t[blocking] = blocking_bound == Bound::lower ? t_min_ : t_max_;
        }
    }
    out.force_n = Vec3::Zero();
    for (int k = 0; k < n; ++k) {
        const double tk = std::isfinite(t[k]) ? std::clamp(t[k], t_min_, t_max_) : t_min_;
        out.tension_n[k] = tk;
        out.force_n += tk * directions.col(k);
    }
    out.residual_n = (out.force_n - force_n).norm();
    out.clipped = out.residual_n > clip_tol_;
}

}  // namespace videt::haptics
