// A trial's MuJoCo loops in C++ (rskills.sim.control.ArmController.run and .inverse_dynamics, and the collision
// check of rskills.sim.collision; loaded by rskills.sim.native).
//
// Per control block: write the arm actuators' biasprm[0] (feedforward + kd q̇_ref) and ctrl (q_ref), take the
// block's mj_step calls, sample what the run records. Per inverse-dynamics sample: write the state, mj_inverse,
// read the torques. Per pose of the collision check: write the joints, kinematics, collision. The same writes and
// the same MuJoCo calls as the Python loops, so the same numbers bit for bit; only the Python between the calls is
// gone. Nothing here computes a number itself.
//
// Built by `python -m rskills.sim.native.build` against the headers and libmujoco of the installed mujoco wheel.
// C++ so that an error MuJoCo raises (mju_error) is thrown while these functions run, caught here and returned as
// -1 with its message (rskills_last_error), instead of MuJoCo's default handler ending the process.

#include <cstring>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

namespace {

thread_local std::string last_error;

// mju_error's handler while a function below runs: MuJoCo's default prints and exits the process; this throws (the
// Python bindings install their own handler only around their own calls).
void Throw(const char* message) { throw std::runtime_error(message); }

// Runs body() with Throw as MuJoCo's error handler (the previous one restored after); its result, or -1 with the
// error's message in last_error.
template <typename Body>
int Guarded(Body body) {
  void (*previous)(const char*) = mju_user_error;
  mju_user_error = Throw;
  int result = -1;
  try {
    result = body();
  } catch (const std::exception& error) {
    last_error = error.what();
  } catch (...) {
    last_error = "unknown error";
  }
  mju_user_error = previous;
  return result;
}

}  // namespace

extern "C" {

// MuJoCo's message of the last error a function below returned -1 for.
const char* rskills_last_error(void) { return last_error.c_str(); }

// The MuJoCo headers this library was compiled against (mjVERSION_HEADER); the loader compares it with mj_version.
int rskills_header_version(void) { return mjVERSION_HEADER; }

// One run of control blocks: what rskills_run_blocks reads and writes (rskills.sim.native.BlockRun, field for field).
struct BlockRun {
  mjModel* m;
  mjData* d;
  const int* steps;    // (K,) physics steps per block
  const double* bias;  // rows of nu doubles per block: biasprm[0] and ctrl of actuators act0 .. act0 + nu - 1
  const double* ref;
  int act0;
  int nu;
  int watch;         // nonzero: return right after a block with contacts (d->ncon > 0), or after the first block
  int had_contacts;  // without them that follows one with them (had_contacts updated, watch_due set to 1)
  int watch_due;
  double* states;  // if not NULL: mj_getState(state_spec) at each block's end into row k + 1 (of mj_stateSize
  int state_spec;  // doubles), and the paddle site's position into row k of paddle (3 doubles per block)
  double* paddle;
  int paddle_site;
  double* qs;  // if not NULL (and states is NULL): qpos[qadr ..] and qvel[vadr ..] (dofs each) into row k + 1
  double* qds;
  int qadr;
  int vadr;
  int dofs;
};

int rskills_block_run_size(void) { return sizeof(BlockRun); }

// Runs blocks k0, k0 + 1, ... up to stop (exclusive) of the run r and returns the index after the last block run,
// or -1 if MuJoCo raised an error (the state is then MuJoCo's at the error).
int rskills_run_blocks(BlockRun* r, int k0, int stop) {
  mjModel* m = r->m;
  mjData* d = r->d;
  r->watch_due = 0;
  const int nstate = r->states ? mj_stateSize(m, r->state_spec) : 0;
  return Guarded([&] {
    for (int k = k0; k < stop; ++k) {
      const double* b = r->bias + static_cast<long>(k) * r->nu;
      const double* c = r->ref + static_cast<long>(k) * r->nu;
      for (int i = 0; i < r->nu; ++i) {
        m->actuator_biasprm[(r->act0 + i) * mjNBIAS] = b[i];
        d->ctrl[r->act0 + i] = c[i];
      }
      for (int s = 0; s < r->steps[k]; ++s) mj_step(m, d);
      if (r->states) {
        mj_getState(m, d, r->states + static_cast<long>(k + 1) * nstate, r->state_spec);
        std::memcpy(r->paddle + 3L * k, d->site_xpos + 3L * r->paddle_site, 3 * sizeof(double));
      } else if (r->qs) {
        std::memcpy(r->qs + static_cast<long>(k + 1) * r->dofs, d->qpos + r->qadr, r->dofs * sizeof(double));
        std::memcpy(r->qds + static_cast<long>(k + 1) * r->dofs, d->qvel + r->vadr, r->dofs * sizeof(double));
      }
      if (r->watch && (d->ncon > 0 || r->had_contacts)) {
        r->had_contacts = d->ncon > 0;
        r->watch_due = 1;
        return k + 1;
      }
    }
    return stop;
  });
}

// Inverse dynamics of n samples: per sample k, qpos[qadr ..], qvel[vadr ..], qacc[vadr ..] (dofs each) set from
// row k of q, qd, qdd, mj_inverse, and qfrc_inverse[vadr ..] into row k of out. Returns 0, or -1 on a MuJoCo error.
int rskills_inverse_dynamics(const mjModel* m, mjData* d, int n, const double* q, const double* qd,
                             const double* qdd, double* out, int qadr, int vadr, int dofs) {
  const size_t row = dofs * sizeof(double);
  return Guarded([&] {
    for (long k = 0; k < n; ++k) {
      std::memcpy(d->qpos + qadr, q + k * dofs, row);
      std::memcpy(d->qvel + vadr, qd + k * dofs, row);
      std::memcpy(d->qacc + vadr, qdd + k * dofs, row);
      mj_inverse(m, d);
      std::memcpy(out + k * dofs, d->qfrc_inverse + vadr, row);
    }
    return 0;
  });
}

// The collision check's search (rskills.sim.collision.CollisionChecker.check): for poses k = k0, k0 + 1, ... < n,
// qpos[qadr ..] (dofs) from row k of q, mj_kinematics, mj_collision; returns the first k with contacts (the data
// left at that pose), n if none, or -1 on a MuJoCo error.
int rskills_first_pose_in_contact(const mjModel* m, mjData* d, int k0, int n, const double* q, int qadr, int dofs) {
  return Guarded([&] {
    for (int k = k0; k < n; ++k) {
      std::memcpy(d->qpos + qadr, q + static_cast<long>(k) * dofs, dofs * sizeof(double));
      mj_kinematics(m, d);
      mj_collision(m, d);
      if (d->ncon > 0) return k;
    }
    return n;
  });
}

}  // extern "C"
