// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace raysuite::fluid
{

/// The sampling data of a ray's candidates (sorted by entry) in columns,
/// so that phi at a point along the ray sums eight kernels per AVX2
/// instruction (chosen at run time; scalar elsewhere). Each sample reads
/// only the kernels that have begun, as the sorted scalar loop did.
class CandidateColumns
{
public:
  /// From intervals with members T0, T1, C, R, S, W (sorted by T0).
  template <typename Interval>
  void Assign(const std::vector<Interval>& sorted)
  {
    this->Count = sorted.size();
    const std::size_t padded = (this->Count + 7) / 8 * 8;
    for (std::vector<float>* column :
      { &this->T0, &this->T1, &this->C, &this->R, &this->S, &this->W })
    {
      column->resize(padded);
    }
    for (std::size_t i = 0; i < this->Count; ++i)
    {
      this->T0[i] = sorted[i].T0;
      this->T1[i] = sorted[i].T1;
      this->C[i] = sorted[i].C;
      this->R[i] = sorted[i].R;
      this->S[i] = sorted[i].S;
      this->W[i] = sorted[i].W;
    }
    for (std::size_t i = this->Count; i < padded; ++i)
    {
      this->T0[i] = 3.4e38f; // never begins
      this->T1[i] = -1.0f;
      this->C[i] = this->R[i] = this->S[i] = this->W[i] = 0.0f;
    }
  }

  /// Sum of W P(sqrt(R + S (t - C)^2)) over the candidates with
  /// T0 <= t <= T1; adds how many those were to `evaluations`.
  float Field(float t, std::uint64_t& evaluations) const;

private:
  float FieldScalar(float t, std::uint64_t& evaluations) const;
  float FieldAvx2(float t, std::uint64_t& evaluations) const;

  std::size_t Count = 0;
  std::vector<float> T0, T1, C, R, S, W;
};

} // namespace raysuite::fluid
