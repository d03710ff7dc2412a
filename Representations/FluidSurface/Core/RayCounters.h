// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>

namespace raysuite::fluid
{

/// Work done by the ray caster, counted so that tests can prove that work
/// for an effect that is off or cannot show is absent.
struct RayCounters
{
  std::uint64_t PrimaryRays = 0;
  std::uint64_t FirstPassHits = 0;     ///< surfaces found with offset culling
  std::uint64_t FullTraversals = 0;    ///< second passes without culling
  std::uint64_t KernelCandidates = 0;  ///< ellipsoids gathered
  std::uint64_t KernelEvaluations = 0; ///< P(||G r||) evaluated
  std::uint64_t Samples = 0;           ///< field samples along rays
  std::uint64_t BisectionSteps = 0;
  std::uint64_t AttributeInterpolations = 0;
  std::uint64_t AmbientOcclusionRays = 0;
  std::uint64_t ShadowRays = 0;
  std::uint64_t ContinuationRays = 0; ///< rays behind transparent layers

  RayCounters& operator+=(const RayCounters& o)
  {
    this->PrimaryRays += o.PrimaryRays;
    this->FirstPassHits += o.FirstPassHits;
    this->FullTraversals += o.FullTraversals;
    this->KernelCandidates += o.KernelCandidates;
    this->KernelEvaluations += o.KernelEvaluations;
    this->Samples += o.Samples;
    this->BisectionSteps += o.BisectionSteps;
    this->AttributeInterpolations += o.AttributeInterpolations;
    this->AmbientOcclusionRays += o.AmbientOcclusionRays;
    this->ShadowRays += o.ShadowRays;
    this->ContinuationRays += o.ContinuationRays;
    return *this;
  }
};

} // namespace raysuite::fluid
