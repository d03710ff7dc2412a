// SPDX-License-Identifier: BSD-3-Clause
#include "CandidateColumns.h"

#include "SmootherstepKernel.h"

#include <immintrin.h>

#include <cmath>

namespace raysuite::fluid
{

float CandidateColumns::Field(float t, std::uint64_t& evaluations) const
{
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return avx2 ? this->FieldAvx2(t, evaluations) : this->FieldScalar(t, evaluations);
}

float CandidateColumns::FieldScalar(float t, std::uint64_t& evaluations) const
{
  float phi = 0.0f;
  for (std::size_t i = 0; i < this->Count && t >= this->T0[i];
       ++i) // sorted: the rest have not begun
  {
    if (t <= this->T1[i])
    {
      const float d = t - this->C[i];
      phi += this->W[i] * ReversedSmootherstep(std::sqrt(this->R[i] + this->S[i] * d * d));
      ++evaluations;
    }
  }
  return phi;
}

__attribute__((target("avx2,fma"))) float CandidateColumns::FieldAvx2(
  float t, std::uint64_t& evaluations) const
{
  const __m256 vt = _mm256_set1_ps(t), one = _mm256_set1_ps(1.0f);
  __m256 phi = _mm256_setzero_ps();
  std::uint64_t count = 0;
  for (std::size_t i = 0; i < this->Count; i += 8)
  {
    const __m256 begun = _mm256_cmp_ps(_mm256_loadu_ps(&this->T0[i]), vt, _CMP_LE_OQ);
    if (_mm256_movemask_ps(begun) == 0)
    {
      break; // sorted: none of the rest has begun
    }
    const __m256 covers =
      _mm256_and_ps(begun, _mm256_cmp_ps(vt, _mm256_loadu_ps(&this->T1[i]), _CMP_LE_OQ));
    const int lanes = _mm256_movemask_ps(covers);
    if (lanes == 0)
    {
      continue;
    }
    count += unsigned(__builtin_popcount(unsigned(lanes)));
    const __m256 d = _mm256_sub_ps(vt, _mm256_loadu_ps(&this->C[i]));
    const __m256 x = _mm256_sqrt_ps(_mm256_fmadd_ps(
      _mm256_loadu_ps(&this->S[i]), _mm256_mul_ps(d, d), _mm256_loadu_ps(&this->R[i])));
    // 1 - x^3 (x (6 x - 15) + 10), zero from x = 1 on (ReversedSmootherstep).
    const __m256 inner = _mm256_fmadd_ps(
      x, _mm256_fmsub_ps(_mm256_set1_ps(6.0f), x, _mm256_set1_ps(15.0f)), _mm256_set1_ps(10.0f));
    const __m256 p = _mm256_fnmadd_ps(_mm256_mul_ps(_mm256_mul_ps(x, x), x), inner, one);
    const __m256 inside = _mm256_and_ps(covers, _mm256_cmp_ps(x, one, _CMP_LT_OQ));
    phi = _mm256_add_ps(phi, _mm256_and_ps(inside, _mm256_mul_ps(_mm256_loadu_ps(&this->W[i]), p)));
  }
  evaluations += count;
  const __m128 half = _mm_add_ps(_mm256_castps256_ps128(phi), _mm256_extractf128_ps(phi, 1));
  const __m128 pair = _mm_add_ps(half, _mm_movehl_ps(half, half));
  return _mm_cvtss_f32(_mm_add_ss(pair, _mm_shuffle_ps(pair, pair, 1)));
}

} // namespace raysuite::fluid
