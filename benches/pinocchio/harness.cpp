// Pinocchio side of `benches/pinocchio.rs`: loads a URDF with Pinocchio's
// parser (fixed base, or with a free-flyer root joint), reads the input sets
// the Rust side wrote, and answers commands on stdin, one per line, so that
// the Rust side can check agreement first and then alternate timed batches of
// both libraries in one run:
//
//   names                 joint names in Pinocchio's order, one line (the
//                         free-flyer is `root_joint`)
//   eval FUNCTION I       FUNCTION's output on input set I, one line
//   time FUNCTION ITERS   ITERS calls cycling through the input sets: total ns
//   quit
//
// Usage: harness [--free-flyer] URDF INPUTS TIP[,TIP...]. With --free-flyer
// the model is built with `urdf::buildModel(URDF, JointModelFreeFlyer(), ..)`,
// whose conventions are symdyn's floating base: q = [x y z, qx qy qz qw,
// joints], v = [base linear, base angular, both in the base frame; joints].
// INPUTS: a line "NQ NV SETS", a line of symdyn's joint names (its order,
// the free-flyer left out), then per set one line of NQ + 3 NV numbers q, v,
// v̇, τ in symdyn's coordinates and order: the free-flyer's 7 (the quaternion
// must be unit: checked here) and one angle per joint (a continuous joint,
// two coordinates cos/sin in Pinocchio, is converted here). Joints are
// matched by name (Pinocchio orders a link's children by joint name, symdyn
// by their order in the file): inputs are moved to Pinocchio's order, and
// outputs back to symdyn's. Matrices are printed row-major, %.17g.
//
// Built by scripts/pinocchio.sh against the `pin` wheel from PyPI, -O3
// -march=native, with the algorithms compiled here (not the wheel's
// precompiled instantiations). The model is built by the wheel's URDF parser
// and destroyed here, so Eigen's alignment and allocator must be the wheel's
// (an x86-64 baseline build: 16-byte alignment, plain malloc): with AVX,
// Eigen would otherwise align to 32/64 bytes and free through its own
// offset-storing allocator what glibc's malloc allocated (a crash in
// ~ModelTpl). Hence EIGEN_MAX_ALIGN_BYTES=16, EIGEN_MAX_STATIC_ALIGN_BYTES=16
// and EIGEN_MALLOC_ALREADY_ALIGNED=1; vectorised code still uses AVX, with
// unaligned loads.

#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/regressor.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#if EIGEN_MAX_ALIGN_BYTES != 16 || EIGEN_MAX_STATIC_ALIGN_BYTES != 16 || !EIGEN_MALLOC_ALREADY_ALIGNED
#error "build with the wheel's alignment and allocator: see the comment above"
#endif

using namespace pinocchio;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// Keeps a result alive without a call through a pointer (like black_box).
template <typename T> static inline void keep(T const &x) { asm volatile("" : : "g"(&x) : "memory"); }

struct Set {
  VectorXd q, v, a, tau;
};

// Pointers, not objects: a global Model would be constructed before the
// template static Model::gravity981 it copies is initialised (zero gravity).
static Model *pmodel;
static Data *data;
static std::vector<Set> sets;
static std::vector<FrameIndex> tips;
// The joints supporting any tip, in Pinocchio's (topological) order.
static std::vector<JointIndex> tip_joints;
static MatrixXd J, dg;

// Forward kinematics of the joints supporting the first tip only (the path
// to it, as the generated `fk` computes), with Pinocchio's own joint step.
static void fk_path(const VectorXd &q) {
  const Model &model = *pmodel;
  const FrameIndex f = tips[0];
  const JointIndex parent = model.frames[f].parentJoint;
  typedef impl::ForwardKinematicZeroStep<double, 0, JointCollectionDefaultTpl, VectorXd> Step;
  for (JointIndex j : model.supports[parent]) {
    if (j == 0) continue;
    Step::run(model.joints[j], data->joints[j], Step::ArgsType(model, *data, q));
  }
  data->oMf[f] = data->oMi[parent] * model.frames[f].placement;
}

// Forward kinematics of the joints supporting any tip (the union of their
// paths, as the generated `fk_<tip>` of every tip compute between them), then
// every tip's frame placement.
static void fk_tips(const VectorXd &q) {
  const Model &model = *pmodel;
  typedef impl::ForwardKinematicZeroStep<double, 0, JointCollectionDefaultTpl, VectorXd> Step;
  for (JointIndex j : tip_joints) Step::run(model.joints[j], data->joints[j], Step::ArgsType(model, *data, q));
  for (FrameIndex f : tips) data->oMf[f] = data->oMi[model.frames[f].parentJoint] * model.frames[f].placement;
}

// Pinocchio's velocity index -> symdyn's (joints matched by name: Pinocchio
// orders a link's children by joint name, symdyn by the order in the file).
static std::vector<Eigen::Index> to_symdyn;
static bool permuted = false;

// `m` row-major, with its rows (`pr`) and/or columns (`pc`), indexed by
// Pinocchio's velocity index, moved to symdyn's.
static void row_major(std::ostringstream &o, const MatrixXd &pm, bool pr = false, bool pc = false) {
  MatrixXd m(pm.rows(), pm.cols());
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) m(pr ? to_symdyn[r] : r, pc ? to_symdyn[c] : c) = pm(r, c);
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      char b[32];
      std::snprintf(b, sizeof b, "%.17g ", m(r, c));
      o << b;
    }
}

// One call of each function; `show` prints the result of the last call.
#define FUNCTIONS(X)                                                                  \
  X(fk, { fk_path(s.q); keep(d.oMf[tips[0]]); },                                      \
    { row_major(o, d.oMf[tips[0]].toHomogeneousMatrix()); })                          \
  X(fk_all,                                                                           \
    {                                                                                 \
      forwardKinematics(model, d, s.q);                                               \
      for (FrameIndex f : tips) { updateFramePlacement(model, d, f); keep(d.oMf[f]); } \
    },                                                                                \
    { for (FrameIndex f : tips) row_major(o, d.oMf[f].toHomogeneousMatrix()); })      \
  X(fk_feet, { fk_tips(s.q); for (FrameIndex f : tips) keep(d.oMf[f]); },             \
    { for (FrameIndex f : tips) row_major(o, d.oMf[f].toHomogeneousMatrix()); })      \
  X(jacobian,                                                                         \
    { computeFrameJacobian(model, d, s.q, tips[0], LOCAL_WORLD_ALIGNED, J); keep(J); }, \
    { row_major(o, J, false, true); })                                                \
  X(mass_matrix, { crba(model, d, s.q); keep(d.M); },                                 \
    {                                                                                 \
      MatrixXd m = d.M;                                                               \
      m.triangularView<Eigen::StrictlyLower>() = m.transpose();                       \
      row_major(o, m, true, true);                                                    \
    })                                                                                \
  X(gravity, { computeGeneralizedGravity(model, d, s.q); keep(d.g); },                \
    { row_major(o, d.g.transpose(), false, true); })                                  \
  X(inverse_dynamics, { rnea(model, d, s.q, s.v, s.a); keep(d.tau); },                \
    { row_major(o, d.tau.transpose(), false, true); })                                \
  X(forward_dynamics, { aba(model, d, s.q, s.v, s.tau); keep(d.ddq); },               \
    { row_major(o, d.ddq.transpose(), false, true); })                                \
  X(coriolis_matrix, { computeCoriolisMatrix(model, d, s.q, s.v); keep(d.C); },       \
    { row_major(o, d.C, true, true); })                                               \
  X(centroidal_momentum_matrix, { computeCentroidalMap(model, d, s.q); keep(d.Ag); }, \
    { row_major(o, d.Ag, false, true); })                                             \
  X(gravity_derivatives, { computeGeneralizedGravityDerivatives(model, d, s.q, dg); keep(dg); }, \
    { row_major(o, dg, true, true); })                                                \
  X(inverse_dynamics_derivatives,                                                     \
    { computeRNEADerivatives(model, d, s.q, s.v, s.a); keep(d.dtau_dq); keep(d.dtau_dv); }, \
    { row_major(o, d.dtau_dq, true, true); row_major(o, d.dtau_dv, true, true); })    \
  X(forward_dynamics_derivatives,                                                     \
    { computeABADerivatives(model, d, s.q, s.v, s.tau); keep(d.ddq_dq); keep(d.ddq_dv); }, \
    { row_major(o, d.ddq_dq, true, true); row_major(o, d.ddq_dv, true, true); })      \
  X(regressor,                                                                        \
    { computeJointTorqueRegressor(model, d, s.q, s.v, s.a); keep(d.jointTorqueRegressor); }, \
    {                                                                                 \
      /* the parameter columns are per body, in Pinocchio's order: not mapped */      \
      if (permuted) o << "error: regressor with joints in another order";             \
      else row_major(o, d.jointTorqueRegressor);                                      \
    })

#define DEFINE(name, body, print)                                                     \
  static inline void run_##name(const Set &s) { const Model &model = *pmodel; Data &d = *data; body } \
  static void show_##name(std::ostringstream &o) { const Model &model = *pmodel; Data &d = *data; (void)model; (void)d; print }
FUNCTIONS(DEFINE)

// The timed loop, one instance per function (the call is inlined; nothing is
// dispatched per iteration).
template <void (*F)(const Set &)> static long long timed(long iters, size_t mask) {
  auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < iters; ++k) F(sets[(k + 1) & mask]);
  auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
}

// `eval` (iters < 0: run on set `i` and print) or `time` (iters calls).
static bool dispatch(const std::string &fn, size_t i, long iters, std::ostringstream &o) {
  const size_t mask = sets.size() - 1;  // a power of two, checked on the Rust side
#define CASE(name, body, print)                                                       \
  if (fn == #name) {                                                                  \
    if (iters < 0) {                                                                  \
      run_##name(sets[i]);                                                            \
      show_##name(o);                                                                 \
    } else {                                                                          \
      o << timed<run_##name>(iters, mask);                                            \
    }                                                                                 \
    return true;                                                                      \
  }
  FUNCTIONS(CASE)
  return false;
}

int main(int argc, char **argv) {
  bool free_flyer = argc > 1 && std::string(argv[1]) == "--free-flyer";
  if (free_flyer) {
    --argc;
    ++argv;
  }
  if (argc != 4) {
    std::cerr << "usage: harness [--free-flyer] URDF INPUTS TIP[,TIP...]\n";
    return 2;
  }
  Model model;
  if (free_flyer)
    pinocchio::urdf::buildModel(argv[1], JointModelFreeFlyer(), model);
  else
    pinocchio::urdf::buildModel(argv[1], model);
  pmodel = &model;
  data = new Data(model);
  J = MatrixXd::Zero(6, model.nv);
  dg = MatrixXd::Zero(model.nv, model.nv);
  std::stringstream tl(argv[3]);
  for (std::string t; std::getline(tl, t, ',');) {
    if (!model.existFrame(t)) {
      std::cerr << "harness: " << argv[1] << ": no frame `" << t << "`\n";
      return 1;
    }
    tips.push_back(model.getFrameId(t));
  }
  std::vector<bool> supports_tip(model.njoints, false);
  for (FrameIndex f : tips)
    for (JointIndex j : model.supports[model.frames[f].parentJoint]) supports_tip[j] = true;
  for (JointIndex j = 1; j < (JointIndex)model.njoints; ++j)
    if (supports_tip[j]) tip_joints.push_back(j);
  // symdyn's coordinates: the free-flyer's 7 (6 velocities), then one per
  // joint, in the order of the joint names on the inputs' second line.
  const int ff = free_flyer ? 1 : 0;
  const int nq = model.nv + ff, nv = model.nv, base_q = 7 * ff, base_v = 6 * ff;
  std::ifstream in(argv[2]);
  int inq = 0, inv = 0, count = 0;
  in >> inq >> inv >> count;
  if (!in || inq != nq || inv != nv) {
    std::cerr << "harness: " << argv[2] << ": nq " << inq << ", nv " << inv << "; Pinocchio's model needs nq "
              << nq << ", nv " << nv << " (symdyn's coordinates)\n";
    return 1;
  }
  std::vector<std::string> names(nv - base_v);
  for (auto &n : names) in >> n;
  // Per Pinocchio joint j >= 1: symdyn's index of its coordinate and velocity.
  std::vector<int> sym_q(model.njoints, -1), sym_v(model.njoints, -1);
  to_symdyn.assign(nv, -1);
  for (JointIndex j = 1; j < (JointIndex)model.njoints; ++j) {
    const int iv = model.idx_vs[j];
    if (free_flyer && j == 1) {
      if (model.nqs[j] != 7 || model.nvs[j] != 6) {
        std::cerr << "harness: " << argv[1] << ": no free-flyer root joint\n";
        return 1;
      }
      sym_q[j] = 0;
      sym_v[j] = 0;
      for (int k = 0; k < 6; ++k) to_symdyn[iv + k] = k;
      continue;
    }
    const auto it = std::find(names.begin(), names.end(), model.names[j]);
    if (model.nvs[j] != 1 || it == names.end()) {
      std::cerr << "harness: " << argv[1] << ": Pinocchio's joint " << model.names[j] << " (nv " << model.nvs[j]
                << ") is not one of symdyn's\n";
      return 1;
    }
    const int k = int(it - names.begin());
    sym_q[j] = base_q + k;
    sym_v[j] = base_v + k;
    to_symdyn[iv] = base_v + k;
    if (to_symdyn[iv] != iv) permuted = true;
  }
  for (int i = 0; i < nv; ++i)
    if (std::count(to_symdyn.begin(), to_symdyn.end(), i) != 1) {
      std::cerr << "harness: " << argv[2] << ": symdyn's velocity " << i << " has no Pinocchio counterpart\n";
      return 1;
    }
  for (int k = 0; k < count; ++k) {
    Set s;
    VectorXd coords(nq), v(nv), a(nv), tau(nv);
    for (int i = 0; i < nq; ++i) in >> coords[i];
    for (int i = 0; i < nv; ++i) in >> v[i];
    for (int i = 0; i < nv; ++i) in >> a[i];
    for (int i = 0; i < nv; ++i) in >> tau[i];
    if (!in) {
      std::cerr << "harness: " << argv[2] << ": short input set " << k << "\n";
      return 1;
    }
    s.q.resize(model.nq);
    s.v.resize(nv);
    s.a.resize(nv);
    s.tau.resize(nv);
    for (int i = 0; i < nv; ++i) {
      s.v[i] = v[to_symdyn[i]];
      s.a[i] = a[to_symdyn[i]];
      s.tau[i] = tau[to_symdyn[i]];
    }
    for (JointIndex j = 1; j < (JointIndex)model.njoints; ++j) {
      const int iq = model.idx_qs[j], c = sym_q[j];
      if (free_flyer && j == 1) {  // [x y z qx qy qz qw] in both
        s.q.segment<7>(iq) = coords.segment<7>(c);
        const double norm = coords.segment<4>(c + 3).norm();
        if (std::abs(norm - 1.0) > 1e-12) {
          std::cerr << "harness: " << argv[2] << ": input set " << k << ": base quaternion of norm " << norm
                    << ", not unit\n";
          return 1;
        }
      } else if (model.nqs[j] == 1)
        s.q[iq] = coords[c];
      else if (model.nqs[j] == 2) {  // continuous: cos, sin
        s.q[iq] = std::cos(coords[c]);
        s.q[iq + 1] = std::sin(coords[c]);
      } else {
        std::cerr << "harness: joint " << model.names[j] << " has nq " << model.nqs[j] << "\n";
        return 1;
      }
    }
    sets.push_back(s);
  }
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream cmd(line);
    std::string op, fn;
    cmd >> op;
    std::ostringstream out;
    if (op == "quit") break;
    if (op == "names") {
      for (JointIndex j = 1; j < (JointIndex)model.njoints; ++j) out << model.names[j] << ' ';
    } else if (op == "eval" || op == "time") {
      long arg = -1;
      cmd >> fn >> arg;
      const bool eval = op == "eval";
      if (arg < 0 || (eval && (size_t)arg >= sets.size()) ||
          !dispatch(fn, eval ? (size_t)arg : 0, eval ? -1 : arg, out)) {
        out.str("");
        out << "error: bad " << op << " " << fn;
      }
    } else {
      out << "error: unknown command";
    }
    std::cout << out.str() << std::endl;
  }
  delete data;
  return 0;
}
