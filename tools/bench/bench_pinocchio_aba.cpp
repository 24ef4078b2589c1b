// bench_pinocchio_aba.cpp: Pinocchio's C++ pinocchio::aba against the kernel's sk_aba on
// the same planar chain and state, in one process, interleaved: the C++ side of
// tools/bench/bench_pinocchio.py, which builds it against the pin wheel's headers
// (header-only, -O3 -DNDEBUG) and libsnakekernel.a.
//
// stdin: the output of `bench_kernel --state N` (the frictionless state: q, qd, tau and
// sk_aba's qdd).  stdout: one line
//   N PIN_NS SK_NS MAXREL
// the medians of 21 interleaved batches of about 1 ms each (thread CPU time per call) of
// pinocchio::aba and sk_aba, and the largest difference of the accelerations (Pinocchio's
// mapped back to the kernel's theta_i) relative to the largest |qdd|.
//
// The chain is bench_pinocchio.py's: prismatic x and y, then one revolute z joint per link
// (the first link's angle, then the relative angles psi_i = theta_i - theta_{i-1}, whose
// generalized force is -tau_i), a body of the kernel's mass, centre and Izz on each; no
// gravity, no friction.  Exit 2 on bad input.
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/multibody.hpp>

#include "snake/kernel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <string>
#include <vector>

namespace {

double thread_ns()
{
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e9 * double(ts.tv_sec) + double(ts.tv_nsec);
}

pinocchio::Model chain(int n, double mass, double half_len, double inertia)
{
    using namespace pinocchio;
    Model model;
    model.gravity.setZero();
    JointIndex j = model.addJoint(0, JointModelPX(), SE3::Identity(), "x");
    j = model.addJoint(j, JointModelPY(), SE3::Identity(), "y");
    for (int i = 0; i < n; i++) {
        SE3 place = SE3::Identity();
        if (i > 0) place.translation() << 2.0 * half_len, 0.0, 0.0;
        j = model.addJoint(j, JointModelRZ(), place, "j" + std::to_string(i));
        const Eigen::Vector3d c(half_len, 0.0, 0.0);
        const Eigen::Matrix3d ic = Eigen::Matrix3d::Identity() * inertia;
        model.appendBodyToJoint(j, Inertia(mass, c, ic), SE3::Identity());
    }
    return model;
}

bool read_row(std::vector<double> &row, int len)
{
    row.resize(size_t(len));
    for (double &x : row)
        if (!(std::cin >> x) || !std::isfinite(x)) return false;
    return true;
}

double median(std::vector<double> v)
{
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
}

} // namespace

int main()
{
    std::string w[4];
    int n = 0;
    double mass = 0, half_len = 0, inertia = 0;
    std::vector<double> q, qd, tau, qdd;
    if (!(std::cin >> w[0] >> n >> w[1] >> mass >> w[2] >> half_len >> w[3] >> inertia) ||
        w[0] != "links" || n < SK_MIN_LINKS || n > SK_MAX_LINKS || !read_row(q, n + 2) ||
        !read_row(qd, n + 2) || !read_row(tau, n - 1) || !read_row(qdd, n + 2)) {
        std::fprintf(stderr, "bench_pinocchio_aba: stdin: want the output of bench_kernel --state N\n");
        return 2;
    }

    // the kernel, frictionless, at the given state
    sk_model *m = sk_model_new(n);
    if (!m) return 2;
    m->friction = SK_FRICTION_NONE;
    sk_model_finish(m, NULL, 0);
    sk_data *d = sk_data_new(m);
    if (!d) return 2;
    std::copy(q.begin(), q.end(), d->q);
    std::copy(qd.begin(), qd.end(), d->qd);
    std::copy(tau.begin(), tau.end(), d->tau);

    // Pinocchio, the same state in its coordinates
    const pinocchio::Model model = chain(n, mass, half_len, inertia);
    pinocchio::Data data(model);
    Eigen::VectorXd pq(n + 2), pv(n + 2), pu(n + 2);
    for (int k = 0; k < 2; k++) {
        pq[k] = q[size_t(k)];
        pv[k] = qd[size_t(k)];
        pu[k] = 0.0;
    }
    for (int i = 0; i < n; i++) {
        pq[2 + i] = q[size_t(2 + i)] - (i ? q[size_t(1 + i)] : 0.0);
        pv[2 + i] = qd[size_t(2 + i)] - (i ? qd[size_t(1 + i)] : 0.0);
        pu[2 + i] = i ? -tau[size_t(i - 1)] : 0.0;
    }

    // the accelerations, against the kernel's (theta_i = the running sum of the angles)
    const Eigen::VectorXd a = pinocchio::aba(model, data, pq, pv, pu);
    sk_aba(m, d->ws, d->q, d->qd, d->tau, NULL, d->qdd);
    double scale = 0, diff = 0, th = 0;
    for (int k = 0; k < n + 2; k++) {
        double ak = a[k];
        if (k >= 2) ak = th += a[k];
        scale = std::max(scale, std::fabs(d->qdd[k]));
        diff = std::max(diff, std::fabs(ak - d->qdd[k]));
    }

    // calls per batch: about 1 ms of the slower of the two
    long calls = 1;
    for (;;) {
        const double t = thread_ns();
        for (long k = 0; k < calls; k++) pinocchio::aba(model, data, pq, pv, pu);
        if (thread_ns() - t > 1e6) break;
        calls *= 2;
    }
    std::vector<double> tp, ts;
    for (int r = 0; r < 21; r++) { // interleaved, so that noise hits both alike
        double t = thread_ns();
        for (long k = 0; k < calls; k++) pinocchio::aba(model, data, pq, pv, pu);
        tp.push_back((thread_ns() - t) / double(calls));
        t = thread_ns();
        for (long k = 0; k < calls; k++) sk_aba(m, d->ws, d->q, d->qd, d->tau, NULL, d->qdd);
        ts.push_back((thread_ns() - t) / double(calls));
    }
    std::printf("%d %.1f %.1f %.2e\n", n, median(tp), median(ts), scale > 0 ? diff / scale : diff);
    sk_data_free(d);
    sk_model_free(m);
    return 0;
}
