// gauss_rng.h — deterministic white Gaussian noise. std::mt19937_64's output sequence is
// fixed by the C++ standard, but std::normal_distribution is not, so the normal deviates are
// made here (Box–Muller) and a given --seed gives the same log on every platform.
#ifndef SCENARIO_GEN_GAUSS_RNG_H
#define SCENARIO_GEN_GAUSS_RNG_H

#include <cmath>
#include <cstdint>
#include <random>

namespace scen {

class GaussRng {
public:
    explicit GaussRng(uint64_t seed) : engine_(seed) {}

    // One N(0, 1) deviate. O(1).
    double next()
    {
        if (has_spare_) {
            has_spare_ = false;
            return spare_;
        }
        const double u1 = uniform_open();
        const double u2 = uniform_open();
        const double r = std::sqrt(-2.0 * std::log(u1));
        const double a = 6.283185307179586476925 * u2;
        spare_ = r * std::sin(a);
        has_spare_ = true;
        return r * std::cos(a);
    }

private:
    // Uniform in (0, 1): 53 random bits, never 0 (log) nor 1.
    double uniform_open()
    {
        return (static_cast<double>(engine_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
    }

    std::mt19937_64 engine_;
    double spare_ = 0.0;
    bool has_spare_ = false;
};

}  // namespace scen

#endif  // SCENARIO_GEN_GAUSS_RNG_H
