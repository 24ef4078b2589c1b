/* sc_types.h: the controller's shared enums and bit masks (status, laws, modes,
 * input-presence and fault bits).  Included by controller.h and the module headers. */
#ifndef SC_TYPES_H
#define SC_TYPES_H

#include <stdint.h>

/* Status of calls that can fail. */
typedef enum {
    SC_OK = 0,
    SC_ERR_ARG = 1,    /* NULL pointer                          */
    SC_ERR_RANGE = 2,  /* a parameter out of range, NaN or Inf  */
    SC_ERR_LINKS = 3,  /* link count beyond SC_MAX_LINKS or < 2 */
    SC_ERR_LAYOUT = 4  /* the caller was compiled with another SC_MAX_LINKS or struct
                          layout than the library (controller.h, sc_init)        */
} sc_status;

/* Outer-layer law: the paper's proportional law, or PI with anti-windup. */
typedef enum { SC_LAW_P = 0, SC_LAW_PI = 1 } sc_law;

/* Supervisor modes. */
typedef enum { SC_MODE_IDLE = 0, SC_MODE_RUNNING = 1, SC_MODE_SAFE_STOP = 2 } sc_mode;

/* Input presence bits (sc_input.fresh): which inputs arrived this period. */
#define SC_IN_IMU   (1u << 0)
#define SC_IN_VEL   (1u << 1)
#define SC_IN_CMD   (1u << 2)
/* Joint j (0-based) fresh: bit j of sc_input.joints_fresh. */

/* Fault bits (sc_output.faults): the conditions seen in this period. */
#define SC_FAULT_SENSOR_TIMEOUT (1u << 0) /* a joint, IMU or velocity input is stale */
#define SC_FAULT_CMD_TIMEOUT    (1u << 1) /* the navigation command is stale        */
#define SC_FAULT_BAD_INPUT      (1u << 2) /* NaN/Inf in an input (input ignored)    */
#define SC_FAULT_CMD_LIMITED    (1u << 3) /* a command was clipped to limits        */
#define SC_FAULT_JOINT_TIMEOUT  (1u << 4) /* a joint input is stale (with SENSOR_TIMEOUT):
                                             torques are zero, PD has no feedback     */
#define SC_FAULT_TAU_SATURATED  (1u << 5) /* a joint torque hit tau_max (information) */

#endif
