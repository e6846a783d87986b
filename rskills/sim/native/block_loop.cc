// A trial's MuJoCo loops in C (rskills.sim.control.ArmController.run and .inverse_dynamics, and the collision check
// of rskills.sim.collision; loaded by rskills.sim.native).
//
// Per control block: write the arm actuators' biasprm[0] (feedforward + kd q̇_ref) and ctrl (q_ref), take the
// block's mj_step calls, sample what the run records. Per inverse-dynamics sample: write the state, mj_inverse,
// read the torques. Per pose of the collision check: write the joints, kinematics, collision. The same writes and the same MuJoCo calls as the Python loops, so the same numbers bit for bit;
// only the Python between the calls is gone. Nothing here computes a number itself.
//
// Built by `python -m rskills.sim.native.build` against the headers and libmujoco of the installed mujoco wheel.
// C++ only so that an error MuJoCo raises through the Python bindings' handler (a C++ exception) is caught here
// and returned as a code instead of unwinding through ctypes.

#include <cstring>

#include <mujoco/mujoco.h>

extern "C" {

// The MuJoCo headers this library was compiled against (mjVERSION_HEADER); the loader compares it with mj_version.
int rskills_header_version(void) { return mjVERSION_HEADER; }

// Runs blocks k0, k0 + 1, ... up to stop (exclusive) and returns the index after the last block run, or -1 if
// MuJoCo raised an error (the state is then MuJoCo's at the error).
//
// steps      (K,) physics steps per block
// bias, ref  rows of nu doubles per block: biasprm[0] and ctrl of actuators act0 .. act0 + nu - 1; the row of
//            block k starts at k * row_stride (row_stride 0: one row held for every block)
// watch      if nonzero, return right after a block with contacts (d->ncon > 0) or after the first block without
//            them following one with them (*had_contacts, updated), setting *watch_due to 1; otherwise 0
// states     if not NULL: mj_getState(state_spec) at each block's end into row k + 1 (of mj_stateSize doubles),
//            and paddle (3 doubles per block, row k) the site's position
// qs, qds    if not NULL (and states is NULL): qpos[qadr ..] and qvel[vadr ..] (dofs each) into row k + 1
int rskills_run_blocks(mjModel* m, mjData* d, int k0, int stop, const int* steps, const double* bias,
                       const double* ref, int row_stride, int act0, int nu, int watch, int* had_contacts,
                       int* watch_due, double* states, int state_spec, double* paddle, int paddle_site,
                       double* qs, double* qds, int qadr, int vadr, int dofs) {
  *watch_due = 0;
  const int nstate = states ? mj_stateSize(m, state_spec) : 0;
  try {
    for (int k = k0; k < stop; ++k) {
      const double* b = bias + static_cast<long>(k) * row_stride;
      const double* r = ref + static_cast<long>(k) * row_stride;
      for (int i = 0; i < nu; ++i) {
        m->actuator_biasprm[(act0 + i) * mjNBIAS] = b[i];
        d->ctrl[act0 + i] = r[i];
      }
      for (int s = 0; s < steps[k]; ++s) mj_step(m, d);
      if (states) {
        mj_getState(m, d, states + static_cast<long>(k + 1) * nstate, state_spec);
        std::memcpy(paddle + 3L * k, d->site_xpos + 3L * paddle_site, 3 * sizeof(double));
      } else if (qs) {
        std::memcpy(qs + static_cast<long>(k + 1) * dofs, d->qpos + qadr, dofs * sizeof(double));
        std::memcpy(qds + static_cast<long>(k + 1) * dofs, d->qvel + vadr, dofs * sizeof(double));
      }
      if (watch && (d->ncon > 0 || *had_contacts)) {
        *had_contacts = d->ncon > 0;
        *watch_due = 1;
        return k + 1;
      }
    }
  } catch (...) {
    return -1;
  }
  return stop;
}

// Inverse dynamics of n samples: per sample k, qpos[qadr ..], qvel[vadr ..], qacc[vadr ..] (dofs each) set from
// row k of q, qd, qdd, mj_inverse, and qfrc_inverse[vadr ..] into row k of out. Returns 0, or -1 on a MuJoCo error.
int rskills_inverse_dynamics(const mjModel* m, mjData* d, int n, const double* q, const double* qd,
                             const double* qdd, double* out, int qadr, int vadr, int dofs) {
  const size_t row = dofs * sizeof(double);
  try {
    for (long k = 0; k < n; ++k) {
      std::memcpy(d->qpos + qadr, q + k * dofs, row);
      std::memcpy(d->qvel + vadr, qd + k * dofs, row);
      std::memcpy(d->qacc + vadr, qdd + k * dofs, row);
      mj_inverse(m, d);
      std::memcpy(out + k * dofs, d->qfrc_inverse + vadr, row);
    }
  } catch (...) {
    return -1;
  }
  return 0;
}

// The collision check's search (rskills.sim.collision.CollisionChecker.check): for poses k = k0, k0 + 1, ... < n,
// qpos[qadr ..] (dofs) from row k of q, mj_kinematics, mj_collision; returns the first k with contacts (the data
// left at that pose), n if none, or -1 on a MuJoCo error.
int rskills_first_pose_in_contact(const mjModel* m, mjData* d, int k0, int n, const double* q, int qadr, int dofs) {
  try {
    for (int k = k0; k < n; ++k) {
      std::memcpy(d->qpos + qadr, q + static_cast<long>(k) * dofs, dofs * sizeof(double));
      mj_kinematics(m, d);
      mj_collision(m, d);
      if (d->ncon > 0) return k;
    }
  } catch (...) {
    return -1;
  }
  return n;
}

}  // extern "C"
