#include "measure/profile_sampler.hpp"

#include <algorithm>
#include <cmath>

#include "measure/slab_volume.hpp"

namespace chute {

namespace {
// Bin of a point-like quantity: clamped to bin 0 from below; -1 when above z_max.
int point_bin(const SamplerOptions& o, double z) {
  if (z > o.z_max) return -1;
  return std::max(0, o.bins.index(z));
}
}  // namespace

void sample_grains(const Snapshot& s, const SamplerOptions& opt, ProfileSample& out) {
  const Grains& g = s.grains;
  const DepthBins& b = opt.bins;
  const double th = s.theta_deg * M_PI / 180.0;
  const Vec3 grav(std::sin(th), 0.0, -std::cos(th));
  double* G = out.globals.data();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double z = g.x[i].z() - s.z_base, r = g.r[i];
    const bool flowing = !g.fixed[i];
    // Exact share of the sphere's volume in every bin it reaches.
    const int k0 = std::max(0, b.index(z - r));
    const int k1 = b.index(std::min(z + r, opt.z_max));
    for (int k = k0; k <= k1; ++k) {
      const double v = sphere_slab_volume(z, r, b.lo(k), b.hi(k));
      if (v <= 0.0) continue;
      double* B = out.at(k);
      B[chan::Vol] += v;
      if (flowing) B[chan::VolFlow] += v;
    }
    if (!flowing) continue;
    const Vec3& v = g.v[i];
    const double m = g.m[i];
    G[glob::Ke] += 0.5 * m * v.squaredNorm();
    G[glob::Mvx] += m * v.x();
    G[glob::GravityPower] += m * grav.dot(v);
    const int kc = point_bin(opt, z);
    if (kc < 0) continue;
    double* B = out.at(kc);
    B[chan::Mass] += m;
    B[chan::Mvx] += m * v.x();
    B[chan::Mvy] += m * v.y();
    B[chan::Mvz] += m * v.z();
    B[chan::Mvxx] += m * v.x() * v.x();
    B[chan::Mvyy] += m * v.y() * v.y();
    B[chan::Mvzz] += m * v.z() * v.z();
    B[chan::Mvxy] += m * v.x() * v.y();
    B[chan::Mvxz] += m * v.x() * v.z();
    B[chan::Mvyz] += m * v.y() * v.z();
    B[chan::Grains] += 1.0;
  }
}

void sample_contacts(const Snapshot& s, const SamplerOptions& opt, ProfileSample& out) {
  if (!s.contacts) return;
  const Grains& g = s.grains;
  const DepthBins& b = opt.bins;
  const double mu = s.model.mu;
  double* G = out.globals.data();
  for (const ContactRecord& c : *s.contacts) {
    const bool fi = g.fixed[c.i], fj = g.fixed[c.j];
    if (fi && fj) continue;  // the frozen base's own contacts carry no information
    G[glob::Contacts] += 1.0;
    G[glob::Sliding] += c.sliding ? 1.0 : 0.0;
    G[glob::PowSliding] += c.power_sliding;
    G[glob::PowNormal] += c.power_normal;
    G[glob::PowTangential] += c.power_tangential;

    // Coordination: each flowing end counts one contact in its centre's bin.
    for (const auto idx : {c.i, c.j}) {
      if (g.fixed[idx]) continue;
      const int k = point_bin(opt, g.x[idx].z() - s.z_base);
      if (k >= 0) out.at(k)[chan::ContactEnds] += 1.0;
    }

    // Contact-point quantities.
    const int kp = point_bin(opt, c.point.z() - s.z_base);
    if (kp >= 0) {
      double* B = out.at(kp);
      B[chan::Contacts] += 1.0;
      B[chan::Sliding] += c.sliding ? 1.0 : 0.0;
      B[chan::PowSliding] += c.power_sliding;
      B[chan::PowNormal] += c.power_normal;
      B[chan::PowTangential] += c.power_tangential;
      if (mu > 0.0 && opt.n_hist > 0) {
        const double lim = mu * std::fabs(c.fn);
        const double ratio = lim > 0.0 ? std::min(1.0, c.ft.norm() / lim) : 1.0;
        B[chan::Mobilized] += ratio;
        const int h = std::min(opt.n_hist - 1, static_cast<int>(ratio * opt.n_hist));
        B[chan::Hist0 + h] += 1.0;
      }
    }

    // Contact stress r ⊗ f, shared along the branch vector's z-extent.
    const Vec3 xj(g.x[c.j].x() + c.sx * s.box.lx, g.x[c.j].y() + c.sy * s.box.ly, g.x[c.j].z());
    const Vec3 r = g.x[c.i] - xj;
    const Vec3 f = c.fn * c.n + c.ft;
    double rf[9];
    for (int a = 0; a < 3; ++a)
      for (int q = 0; q < 3; ++q) rf[3 * a + q] = r[a] * f[q];
    const double za = std::min(g.x[c.i].z(), xj.z()) - s.z_base;
    const double zb = std::max(g.x[c.i].z(), xj.z()) - s.z_base;
    const double span = zb - za;
    auto add = [&](int k, double frac) {
      double* B = out.at(k);
      for (int q = 0; q < 9; ++q) B[chan::Sxx + q] += frac * rf[q];
    };
    if (span <= 1e-12 * (1.0 + std::fabs(za))) {
      const int k = b.index(za);
      if (k >= 0 && za <= opt.z_max) add(k, 1.0);
      continue;
    }
    const int k0 = std::max(0, b.index(za));
    const int k1 = b.index(std::min(zb, opt.z_max));
    for (int k = k0; k <= k1; ++k) {
      const double len = std::min(zb, b.hi(k)) - std::max(za, b.lo(k));
      if (len > 0.0) add(k, len / span);
    }
  }
}

void sample_profiles(const Snapshot& s, const SamplerOptions& opt, ProfileSample& out) {
  out.reset(chan::count(opt.n_hist));
  sample_grains(s, opt, out);
  sample_contacts(s, opt, out);
}

}  // namespace chute
