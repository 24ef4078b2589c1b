"""cffi (API mode) builder of ``snake._csnake``: the repository's kernel (kernel/src),
controller (firmware_ctrl/src), wire codec (wire/src) and range sensor
(plant/src/range_sensor.c) sources compiled into one extension module, with the
package's C helpers (_glue.c).  The sources are taken from the repository this package
sits in (the folder above python/), never from a copy."""
import glob
import os

from cffi import FFI

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
KERNEL_H = os.path.join(ROOT, "kernel", "include", "snake", "kernel.h")
if not os.path.isfile(KERNEL_H):
    raise RuntimeError(
        f"snake: the C sources are not at {ROOT} (no kernel/include/snake/kernel.h); "
        "install from a checkout of the repository: pip install ./python")

CDEF = r"""
/* ---- snake/kernel.h ---- */
#define SK_MIN_LINKS ...
#define SK_MAX_LINKS ...
typedef enum { SK_FRICTION_NONE, SK_FRICTION_COULOMB, SK_FRICTION_VISCOUS, ... } sk_friction;
typedef enum { SK_RK4, SK_EULER, ... } sk_integrator;
typedef struct {
    int n;
    double *mass; double *half_len; double *half_wid;
    double *mu_t; double *mu_n; double *c_t; double *c_n; double *inertia;
    double gravity; double v_eps; sk_friction friction;
    ...;
} sk_model;
typedef enum { SK_OK, SK_WARN_NONFINITE, SK_WARN_RUNAWAY, ... } sk_status;
typedef struct { sk_status code; long step; int link; ...; } sk_warning;
typedef struct sk_workspace sk_workspace;
typedef struct {
    double t; long step;
    double *q; double *qd; double *qdd; double *tau; double *fext; double *ffric;
    sk_warning warn; sk_workspace *ws;
    ...;
} sk_data;

sk_model *sk_model_new(int n);
void sk_model_free(sk_model *m);
int sk_model_finish(sk_model *m, char *err, size_t errlen);
sk_data *sk_data_new(const sk_model *m);
void sk_data_free(sk_data *d);
void sk_reset(const sk_model *m, sk_data *d);
void sk_friction_eval(const sk_model *m, sk_data *d);
void sk_forward(const sk_model *m, sk_data *d);
void sk_aba(const sk_model *m, sk_workspace *ws, const double *q, const double *qd,
            const double *tau, const double *wext, double *qdd);
sk_status sk_step(const sk_model *m, sk_data *d, double h, sk_integrator integ);
double sk_default_dt(sk_integrator integ);
double sk_kinetic_energy(const sk_model *m, const sk_data *d);
void sk_momentum(const sk_model *m, const sk_data *d, double p[2], double *lz);
void sk_com(const sk_model *m, const sk_data *d, double com[2], double comd[2]);
void sk_link_pose(const sk_model *m, const sk_data *d, int i, double pose[3], double vel[3]);
void sk_link_centres(const sk_model *m, const sk_data *d, double *xy, double *vxy);
const char *sk_warning_str(const sk_warning *w, char *buf, size_t len);
void sk_rnea(const sk_model *m, sk_workspace *ws, const double *q, const double *qd,
             const double *qdd, const double *wext, double *gf);
void sk_gf_to_torques(const sk_model *m, const double *gf, double *tau, double base[3]);
void sk_inverse(const sk_model *m, sk_data *d, const double *qdd, double *tau,
                double base[3]);
void sk_mass_matrix(const sk_model *m, sk_workspace *ws, const double *q, double *M);
void sk_link_jacobian(const sk_model *m, const double *q, int idx, double *jac);
void sk_link_jacobians(const sk_model *m, const double *q, double *jac);

/* ---- snakectl/controller.h ---- */
#define SC_MAX_LINKS ...
#define SC_MAX_JOINTS ...
#define SC_IN_IMU ...
#define SC_IN_VEL ...
#define SC_IN_CMD ...
#define SC_FAULT_SENSOR_TIMEOUT ...
#define SC_FAULT_CMD_TIMEOUT ...
#define SC_FAULT_BAD_INPUT ...
#define SC_FAULT_CMD_LIMITED ...
#define SC_FAULT_JOINT_TIMEOUT ...
#define SC_FAULT_TAU_SATURATED ...
typedef enum { SC_OK, SC_ERR_ARG, SC_ERR_RANGE, SC_ERR_LINKS, ... } sc_status;
typedef enum { SC_LAW_P, SC_LAW_PI, ... } sc_law;
typedef enum { SC_MODE_IDLE, SC_MODE_RUNNING, SC_MODE_SAFE_STOP, ... } sc_mode;
typedef struct {
    uint8_t n_links; uint8_t imu_link; float period;
    float alpha; float beta; float omega0; float omega_min; float omega_max; float gamma_max;
    float kp; float kd; float tau_max;
    float k_gamma; float k_omega; sc_law heading_law; sc_law speed_law;
    float ki_gamma; float ki_omega;
    float vel_filter_tc; float heading_filter_tc;
    float sensor_timeout; float cmd_timeout; float speed_cmd_max;
    float phi_max; float start_ramp; float stop_ramp;
    ...;
} sc_config;
typedef struct {
    uint32_t t_us; float phi[...]; float phi_rate[...]; uint64_t joints_fresh;
    float imu_yaw; float imu_rate; float vel[2]; float heading_cmd; float speed_cmd;
    uint32_t fresh; bool start; bool stop;
    ...;
} sc_input;
typedef struct {
    float tau[...]; float phi_ref[...]; float phi_rate_ref[...];
    float heading; float speed; float gamma_c; float omega_c; sc_mode mode; uint32_t faults;
    float heading_cmd; float speed_cmd; float heading_err; float gait_scale;
    ...;
} sc_output;
typedef struct sc_ctrl sc_ctrl;
struct sc_ctrl { ...; };
void sc_config_default(sc_config *cfg, uint8_t n_links);
sc_status sc_init(sc_ctrl *c, const sc_config *cfg);
void sc_reset(sc_ctrl *c);
void sc_step(sc_ctrl *c, const sc_input *in, sc_output *out);

/* ---- snakeplant/range_sensor.h ---- */
typedef struct { double x, y, r; } sp_circle;
typedef struct {
    double fov; double resolution; double range_max; double noise_sd; uint64_t seed;
    double mount;
    ...;
} sp_range_cfg;
typedef struct { int n_beams; double angle_min; ...; } sp_range_sensor;
void sp_range_cfg_default(sp_range_cfg *cfg);
int sp_range_init(sp_range_sensor *s, const sp_range_cfg *cfg, char *err, size_t errlen);
void sp_range_reset(sp_range_sensor *s);
int sp_range_scan(sp_range_sensor *s, const sk_model *m, const sk_data *d,
                  const sp_circle *obs, int n_obs, double pose[3], double *ranges);
double sp_body_clearance(const sk_model *m, const sk_data *d, const sp_circle *obs, int n_obs,
                         int *link, int *obstacle);

/* ---- _glue.h ---- */
int snkpy_batch_step(const sk_model *m, sk_data *const *d, int count, const double *tau,
                     const unsigned char *active, int substeps, double h, int integ, double *q,
                     double *qd, double *comd, int *status);
void snkpy_sense(const sk_model *m, const sk_data *d, int imu_link, double heading_cmd,
                 double speed_cmd, int start, sc_input *in);
int snkpy_closed_loop(const sk_model *m, sk_data *d, sc_ctrl *c, int imu_link,
                      double heading_cmd, double speed_cmd, int start, int substeps, double h,
                      int integ, sc_output *out);
void snkpy_track_observe(const sk_model *m, sk_data *const *d, int count, const double *cmd,
                         const double *lo, const double *hi, double big, float *obs,
                         double *err, double *vpar, double *vperp);
int snkpy_nav_step(const sk_model *m, sk_data *d, sc_ctrl *c, int imu_link,
                   double heading_cmd, double speed_cmd, int start, int periods, int substeps,
                   double h, int integ, const sp_circle *obs, int n_obs, double *min_clear,
                   sp_range_sensor *sensor, double *ranges, sc_output *out);
const char *snkpy_repo_root(void);
"""

# setuptools wants source paths relative to setup.py's folder (python/): the
# repository's sources are one level up.
SETUP_DIR = os.path.dirname(HERE)


def _rel(paths):
    return [os.path.relpath(p, SETUP_DIR).replace(os.sep, "/") for p in paths]


# The controller library as the Makefile builds it: its sources and the wire codec its
# bus port (sc_port) speaks.
SOURCES = _rel(sorted(glob.glob(os.path.join(ROOT, "kernel", "src", "*.c")))
               + sorted(glob.glob(os.path.join(ROOT, "firmware_ctrl", "src", "*.c")))
               + sorted(glob.glob(os.path.join(ROOT, "wire", "src", "*.c")))
               + [os.path.join(ROOT, "plant", "src", "range_sensor.c")]
               + [os.path.join(HERE, "_glue.c")])

ffibuilder = FFI()
ffibuilder.cdef(CDEF)
ffibuilder.set_source(
    "snake._csnake",
    '#include "snake/kernel.h"\n#include "snakectl/controller.h"\n#include "_glue.h"\n'
    "const char *snkpy_repo_root(void) { return SNKPY_REPO_ROOT; }\n",
    sources=SOURCES,
    include_dirs=[os.path.join(ROOT, "kernel", "include"),
                  os.path.join(ROOT, "firmware_ctrl", "include"),
                  os.path.join(ROOT, "wire", "include"),
                  os.path.join(ROOT, "plant", "include"), HERE],
    define_macros=[("SNKPY_REPO_ROOT", '"%s"' % ROOT.replace("\\", "\\\\").replace('"', '\\"')),
                   ("_POSIX_C_SOURCE", "200809L")],
    # As the Makefile builds the kernel: no -ffast-math (bit-identical runs), no errno
    # branch in sqrt.
    extra_compile_args=["-std=c11", "-O2", "-fno-math-errno", "-fno-strict-aliasing"],
    libraries=["m"],
    # rebuild when a header changes, not only a source
    depends=_rel(sorted(glob.glob(os.path.join(ROOT, "kernel", "include", "snake", "*.h"))
                        + glob.glob(os.path.join(ROOT, "kernel", "src", "*.h"))
                        + glob.glob(os.path.join(ROOT, "firmware_ctrl", "include", "snakectl",
                                                 "*.h"))
                        + glob.glob(os.path.join(ROOT, "wire", "include", "snakewire", "*.h"))
                        + glob.glob(os.path.join(ROOT, "plant", "include", "snakeplant", "*.h"))
                        + [os.path.join(HERE, "_glue.h")])),
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
