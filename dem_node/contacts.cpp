// Contact forces every substep. For a pair (i, j) with unit normal n from i to j and overlap
// delta = r_i + r_j - |x_j - x_i| > 0, the contact points move with
//   v_rel = (v_i + w_i x r_i n) - (v_j - w_j x r_j n),
// the model gives the force F on i (-F on j), and the torques are r_i n x F_t on i and r_j n x F_t
// on j (F_t the tangential part of F). A wall is a body at rest of infinite mass and radius.
#include "dem_node/contacts.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "common/scene.hpp"

namespace coflux::dem {

// Below this many pairs (or particles, for the walls) a pass runs on one thread: a pass costs
// about 30 ns per pair, so this keeps each parallel region near half a millisecond of work, far
// above the fork-join cost (a few microseconds on idle cores, much more on a loaded machine).
constexpr size_t kParallelFrom = 16384;

double restitution_beta(double e) {
  if (e <= 0) return -1.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

Contacts::Contacts(const scene::Scene& s, const Grid& g)
    : model_(ContactModelRegistry::instance().make(s.get_string("contacts.model"), s)),
      walls_(walls_from_scene(s, g)),
      list_(s.get_double("contacts.neighbour_skin")) {}

void Contacts::add_contact_force(const Particles& p, Forces& f, double h) {
  const size_t n = p.size();
  list_.update(p);
  const size_t np = list_.pairs();
  pair_force_.resize(np);
  pair_moment_.resize(np);
  pair_touching_.resize(np);
  const auto& first = list_.first();
  const auto& second = list_.second();
  auto& shear = list_.shear();
  const ContactModel& model = *model_;

  auto pair_force = [&](size_t k) {
    const uint32_t i = first[k], j = second[k];
    const Eigen::Vector3d d(p.x[j] - p.x[i], p.y[j] - p.y[i], p.z[j] - p.z[i]);
    const double dist = d.norm(), ri = 0.5 * p.diameter[i], rj = 0.5 * p.diameter[j];
    const double overlap = ri + rj - dist;
    if (overlap <= 0 || dist == 0) {
      pair_touching_[k] = 0;
      shear[k].setZero();  // a pair that parts forgets its tangential spring
      return;
    }
    const Eigen::Vector3d nrm = d / dist;
    const Eigen::Vector3d wi(p.wx[i], p.wy[i], p.wz[i]), wj(p.wx[j], p.wy[j], p.wz[j]);
    const Eigen::Vector3d v_rel =
        Eigen::Vector3d(p.vx[i] - p.vx[j], p.vy[i] - p.vy[j], p.vz[i] - p.vz[j]) +
        (ri * wi + rj * wj).cross(nrm);
    const ContactGeometry c{overlap, nrm, v_rel, ri * rj / (ri + rj),
                            p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j])};
    const Eigen::Vector3d force = model.force(c, Pair::kParticle, shear[k], h);
    pair_force_[k] = force;
    pair_moment_[k] = nrm.cross(force - force.dot(nrm) * nrm);
    pair_touching_[k] = 1;
  };
  // A parallel region costs more than a small system's whole pass: only large ones fork.
  if (np > kParallelFrom) {
#pragma omp parallel for schedule(static)
    for (size_t k = 0; k < np; ++k) pair_force(k);
  } else {
    for (size_t k = 0; k < np; ++k) pair_force(k);
  }
  uint64_t touching = 0;
  for (size_t k = 0; k < np; ++k) {
    if (!pair_touching_[k]) continue;
    ++touching;
    const uint32_t i = first[k], j = second[k];
    const Eigen::Vector3d& F = pair_force_[k];
    const Eigen::Vector3d& M = pair_moment_[k];
    const double ri = 0.5 * p.diameter[i], rj = 0.5 * p.diameter[j];
    f.fx[i] += F.x(), f.fy[i] += F.y(), f.fz[i] += F.z();
    f.fx[j] -= F.x(), f.fy[j] -= F.y(), f.fz[j] -= F.z();
    f.tx[i] += ri * M.x(), f.ty[i] += ri * M.y(), f.tz[i] += ri * M.z();
    f.tx[j] += rj * M.x(), f.ty[j] += rj * M.y(), f.tz[j] += rj * M.z();
  }

  const size_t nw = walls_.size();
  uint64_t wall_touching = 0;
  if (nw > 0) {
    wall_shear_.resize(n * nw, Eigen::Vector3d::Zero());
    auto wall_force = [&](size_t i) {
      uint64_t touching_here = 0;
      const double r = 0.5 * p.diameter[i];
      for (size_t w = 0; w < nw; ++w) {
        Eigen::Vector3d nrm;
        const double overlap = walls_[w].overlap(p.x[i], p.y[i], p.z[i], r, nrm);
        Eigen::Vector3d& sh = wall_shear_[i * nw + w];
        if (overlap <= 0) {
          sh.setZero();
          continue;
        }
        ++touching_here;
        const Eigen::Vector3d wi(p.wx[i], p.wy[i], p.wz[i]);
        const Eigen::Vector3d v_rel =
            Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]) + r * wi.cross(nrm);
        const Eigen::Vector3d F =
            model.force({overlap, nrm, v_rel, r, p.mass[i]}, Pair::kWall, sh, h);
        const Eigen::Vector3d M = r * nrm.cross(F - F.dot(nrm) * nrm);
        f.fx[i] += F.x(), f.fy[i] += F.y(), f.fz[i] += F.z();
        f.tx[i] += M.x(), f.ty[i] += M.y(), f.tz[i] += M.z();
      }
      return touching_here;
    };
    if (n > kParallelFrom) {
#pragma omp parallel for schedule(static) reduction(+ : wall_touching)
      for (size_t i = 0; i < n; ++i) wall_touching += wall_force(i);
    } else {
      for (size_t i = 0; i < n; ++i) wall_touching += wall_force(i);
    }
  }
  ++counters_.calls;
  counters_.particle_evaluations += n;
  pairs_checked_ += np;
  contacts_now_ = touching;
  wall_contacts_now_ = wall_touching;
  contacts_found_ += touching;
  wall_contacts_found_ += wall_touching;
}

nlohmann::json Contacts::counters_json() const {
  return {{"calls", counters_.calls},
          {"particle_evaluations", counters_.particle_evaluations},
          {"model", model_->name()},
          {"walls", walls_.size()},
          {"neighbour_rebuilds", list_.rebuilds()},
          {"listed_pairs", list_.pairs()},
          {"pairs_checked", pairs_checked_},
          {"contacts", contacts_now_},
          {"wall_contacts", wall_contacts_now_},
          {"contacts_found", contacts_found_},
          {"wall_contacts_found", wall_contacts_found_}};
}

void check_contact_step(const scene::Scene& s) {
  const std::string name = s.get_string("contacts.model");
  if (name == "none") return;
  const auto model = ContactModelRegistry::instance().make(name, s);
  // The shortest collisions: the pair of two particles (m/2, r/2) and a particle on a wall (m, r),
  // at the highest impact speed the scene declares.
  const double r = 0.5 * s.get_double("particles.diameter");
  const double m = s.get_double("particles.density") * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double v = s.get_double("contacts.max_impact_speed");
  const double tc = std::min(model->contact_time(0.5 * r, 0.5 * m, v, Pair::kParticle),
                             model->contact_time(r, m, v, Pair::kWall));
  const double h = s.get_double("coupling.interval") / double(s.get_int("dem.substeps"));
  const double limit = kMaxStepFraction * tc;
  if (h > limit) {
    std::ostringstream msg;
    msg.precision(4);
    msg << "the DEM step coupling.interval / dem.substeps = " << h << " s is above the " << name
        << " stability limit " << limit << " s (" << kMaxStepFraction << " of the contact time "
        << tc << " s at contacts.max_impact_speed = " << v << " m/s); use dem.substeps >= "
        << int64_t(std::ceil(s.get_double("coupling.interval") / limit));
    s.fail("dem.substeps", msg.str());
  }
}

}  // namespace coflux::dem
