// Exact arithmetic for the line clippers (internal): floating-point expansions (Shewchuk), sums
// and products of doubles with no rounding, whose sign is exact and whose value rounds to a
// double within a unit of the last place.
#pragma once

#include <array>
#include <cmath>

namespace rf::detail {

/// s + e = a + b exactly, s = fl(a + b) (Knuth's TwoSum: no condition on the magnitudes).
inline void twoSum(double a, double b, double& s, double& e) {
    s = a + b;
    const double bv = s - a;
    const double av = s - bv;
    e = (a - av) + (b - bv);
}

/// p + e = a · b exactly, p = fl(a · b), while a · b neither overflows nor falls below 2^-969
/// (the rounding error of a product is then a double).
inline void twoProduct(double a, double b, double& p, double& e) {
    p = a * b;
    e = std::fma(a, b, -p);
}

/// @brief A real number held exactly as the sum of up to N doubles, nonoverlapping and ordered
/// by increasing magnitude, with no zero components (Shewchuk's expansions). An empty expansion
/// is 0. Every operation is exact while no product overflows or underflows (see twoProduct).
template <int N> struct Expansion {
    std::array<double, N> c{};
    int n = 0;

    static Expansion of(double a) {
        Expansion e;
        if (a != 0.0)
            e.c[0] = a, e.n = 1;
        return e;
    }
    /// a − b, exactly.
    static Expansion difference(double a, double b) {
        Expansion e;
        double s, r;
        twoSum(a, -b, s, r);
        if (r != 0.0)
            e.c[size_t(e.n++)] = r;
        if (s != 0.0)
            e.c[size_t(e.n++)] = s;
        return e;
    }

    /// Adds b (Grow-Expansion with zero elimination, in place): the result stays nonoverlapping
    /// and increasing. N must bound the length of every sum built (past it the smallest parts
    /// would be merged and the sum would no longer be exact).
    void add(double b) {
        double q = b;
        int m = 0;
        for (int i = 0; i < n; ++i) {
            double s, e;
            twoSum(q, c[size_t(i)], s, e);
            q = s;
            if (e != 0.0)
                c[size_t(m++)] = e; // m ≤ i: component i has been read
        }
        if (q != 0.0) {
            if (m < N)
                c[size_t(m++)] = q;
            else
                c[size_t(N - 1)] += q; // only past the capacity
        }
        n = m;
    }
    template <int M> void add(const Expansion<M>& other) {
        for (int i = 0; i < other.n; ++i)
            add(other.c[size_t(i)]);
    }
    template <int M> void subtract(const Expansion<M>& other) {
        for (int i = 0; i < other.n; ++i)
            add(-other.c[size_t(i)]);
    }
    /// Adds a · b for every component a of `e`.
    template <int M> void addProduct(const Expansion<M>& e, double b) {
        for (int i = 0; i < e.n; ++i) {
            double p, r;
            twoProduct(e.c[size_t(i)], b, p, r);
            add(r);
            add(p);
        }
    }
    /// Adds e · f.
    template <int M, int K> void addProduct(const Expansion<M>& e, const Expansion<K>& f) {
        for (int j = 0; j < f.n; ++j)
            addProduct(e, f.c[size_t(j)]);
    }

    /// −1, 0 or +1: the sign of the largest component, which is the sign of the sum.
    int sign() const { return n == 0 ? 0 : c[size_t(n - 1)] > 0.0 ? 1 : -1; }
    /// The sum rounded to a double, from the smallest component up: the components do not
    /// overlap, so the error is below one unit in the last place of the result.
    double value() const {
        double s = 0.0;
        for (int i = 0; i < n; ++i)
            s += c[size_t(i)];
        return s;
    }
};

} // namespace rf::detail
