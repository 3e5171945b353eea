// Fickian particle shifting against clumping, Lind et al. (2012) with the diffusion
// coefficient of Skillen et al. (2013) and the free-surface treatment of Sun et al.
// (2017) (docs/theory/shifting.md):
//   grad C_a = sum_b V_b (1 + R (W_ab / W(dp))^n) grad_a W_ab,   V_b = m / rho_b, n = 4
//   dr_a     = -A h |v_a| dt grad C_a,   |dr_a| <= max_shift
// applied once per step after the RK3 update. Near a free surface (div r_a below
// fs_threshold, div r_a = -sum_b V_b r_ab . grad_a W_ab) or near a wall (a wall particle
// within 2h: Lennard-Jones walls take no part in the sums, so the kernel is cut there
// too), grad C points out of the fluid; there only its tangential part is used: the
// components along the surface normal n = -sum_b V_b grad W / |.| and along the wall
// normal are removed. Splash particles (div r_a < isolated_threshold) are not shifted.
// Off (A = 0) by default: not in the paper.
#pragma once

#include "riada/config.hpp"

namespace riada::physics {

struct ShiftingLind2012 {
  Real A;                   // Skillen's coefficient (1-6; 2 in DualSPHysics)
  Real R;                   // anti-clumping term of grad C (0.2, Lind et al. 2012)
  Real inv_w_dp;            // 1 / W(dp)
  Real fs_threshold;        // div r below this: free surface, tangential shift only
  Real isolated_threshold;  // div r below this: splash, no shift
  Real max_shift;           // cap on |dr| (m)

  // weight of grad_a W_ab in grad C_a
  RIADA_HD Real weight(Real V_b, Real w_ab) const {
    const Real f = w_ab * inv_w_dp;
    const Real f2 = f * f;
    return V_b * (Real(1) + R * f2 * f2);
  }

  // remove from g its component along the unit-free direction n (no-op when n ~ 0)
  template <int Dim>
  RIADA_HD static Vec<Dim> remove_along(Vec<Dim> g, Vec<Dim> n) {
    const Real n2 = norm2(n);
    if (n2 <= Real(0)) return g;
    return g - n * (dot(g, n) / n2);
  }

  // the grad C that the shift uses: whole in the bulk, tangential near a surface or
  // wall (wall_n = 0 when no wall is near), zero for splash particles
  template <int Dim>
  RIADA_HD Vec<Dim> used_gradient(Vec<Dim> grad_c, Vec<Dim> grad_plain, Real div_r, Vec<Dim> wall_n) const {
    if (div_r < isolated_threshold) return Vec<Dim>::zero();
    const bool at_wall = norm2(wall_n) > Real(0);
    if (div_r >= fs_threshold && !at_wall) return grad_c;
    Vec<Dim> g = grad_c;
    Vec<Dim> w = wall_n;
    if (div_r < fs_threshold) {
      g = remove_along(g, grad_plain);
      w = remove_along(w, grad_plain);  // Gram-Schmidt: the two normals made orthogonal
      if (at_wall && norm2(w) < Real(0.01) * norm2(wall_n)) return g;  // wall normal ~ surface normal
    }
    return at_wall ? remove_along(g, w) : g;
  }

  // displacement factor s, dr = s * g (s <= 0)
  RIADA_HD Real factor(Real g_norm, Real h, Real speed, Real dt) const {
    if (g_norm <= Real(0)) return Real(0);
    Real s = A * h * speed * dt;
    if (s * g_norm > max_shift) s = max_shift / g_norm;
    return -s;
  }
};

}  // namespace riada::physics
