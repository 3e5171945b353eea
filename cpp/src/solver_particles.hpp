// Part of the solver's definitions (instantiated by cpp/src/solver.cpp, and for the
// device by cpp/src/cuda/solver_cuda.cu): particles that join and leave the fluid store
// (DESIGN.md "Born and removed particles"), and a particle set replaced by a checkpoint's.
#pragma once

#include <stdexcept>
#include <vector>

#include "riada/solver.hpp"

namespace riada {

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::add_particles(const std::vector<Real>& pos, const std::vector<Real>& vel,
                                           const std::vector<Real>& rho) {
  if (pos.size() % Dim != 0 || vel.size() != pos.size() || (!rho.empty() && rho.size() * Dim != pos.size()))
    throw std::invalid_argument("add_particles: positions and velocities need dim blocks of one size, densities one each");
  const std::uint64_t m = pos.size() / Dim;
  if (fl_.next_id + m > 0xffffffffu)
    throw std::invalid_argument("add_particles: particle ids would pass 2^32 - 1 (ids are never reused)");
  ++version_;
  fl_.append(pos, vel, rho, p_.rho0);
  sort_fluid();
}

template <int Dim, class Kernel, backend::Backend B>
Index Solver<Dim, Kernel, B>::remove_particles(const std::vector<std::uint8_t>& gone) {
  if (gone.size() != fl_.n) throw std::invalid_argument("remove_particles: one flag per particle");
  ++version_;
  std::uint8_t* flags = fl_.leaving_flags();
  B::store(gone.data(), static_cast<std::int64_t>(gone.size()), flags);
  fl_.wrap(grid_);  // as sort_fluid would (nothing to wrap right after a sort)
  fl_.sort(grid_, true);
  return fl_.n;
}

template <int Dim, class Kernel, backend::Backend B>
void Solver<Dim, Kernel, B>::reset_particles(const std::vector<Index>& id, const std::vector<Real>& pos,
                                             const std::vector<Real>& vel, const std::vector<Real>& rho) {
  const std::size_t m = id.size();
  if (m == 0 || pos.size() != m * Dim || vel.size() != m * Dim || rho.size() != m)
    throw std::invalid_argument("reset_particles: ids, positions (dim blocks), velocities and densities of one count");
  ++version_;
  // every particle leaves, then the new set joins under its own ids
  std::uint8_t* flags = fl_.leaving_flags();
  B::fill(flags, static_cast<std::int64_t>(fl_.n), std::uint8_t(1));
  const std::uint64_t next = fl_.next_id, removed = fl_.crossed_removed;
  fl_.sort(grid_, true);
  fl_.crossed_removed = removed;
  fl_.next_id = 0;
  fl_.append(pos, vel, rho, p_.rho0);
  std::uint64_t top = 0;
  for (Index k : id) top = k >= top ? std::uint64_t(k) + 1 : top;
  B::store(id.data(), static_cast<std::int64_t>(m), fl_.id.data());
  fl_.next_id = std::max(next, top);
  sort_fluid();
}

}  // namespace riada
