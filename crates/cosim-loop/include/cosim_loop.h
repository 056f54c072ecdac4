/* The C ABI of libcosim_loop (crate cosim-loop), version 2.
 *
 * A fixed-step Gauss-Seidel loop over FMI 2.0 and FMI 3.0 Co-Simulation instances that the
 * caller has loaded, instantiated and initialized (FMI 3.0: without Event Mode). At every
 * communication point t_k, k = 0 .. n_rows-1:
 *   1. ops[0 .. row_ops-1] in order: a get (fmi2GetReal, fmi3GetFloat64) into / a set
 *      (fmi2SetReal, fmi3SetFloat64) from row k's columns
 *      [column, column + n) (connections: a get of the source, then a set of the destination
 *      from the same columns; master signals: columns the caller filled in before the run);
 *   2. if check != NULL and check_every rows are unchecked, or k is the last point:
 *      check(check_user, first_unchecked, k); non-zero stops the loop (COSIM_STOPPED);
 *   3. unless k is the last point: ops[row_ops ..] in order, then the step of every FMU in
 *      index order: fmi2DoStep(component, times[k], steps[k], fmi2True), or fmi3DoStep(instance,
 *      times[k], steps[k], true, ...).
 * A status above Warning stops the loop (COSIM_FMU_ERROR: fmu, function, status, point, time),
 * and so does an fmi3DoStep that sets terminateSimulation or earlyReturn (status
 * COSIM_STATUS_STEP_ENDED). Inconsistent arguments are refused before any FMU function is called (COSIM_REFUSED,
 * with a message). The library allocates nothing the caller must free and keeps no state.
 */
#ifndef COSIM_LOOP_H
#define COSIM_LOOP_H

#include <stddef.h>
#include <stdint.h>

#define COSIM_ABI_VERSION 2

/* CosimOp.kind */
#define COSIM_OP_GET 0
#define COSIM_OP_SET 1
/* CosimResult.function */
#define COSIM_FN_GET_REAL 0
#define COSIM_FN_SET_REAL 1
#define COSIM_FN_DO_STEP 2
/* CosimResult.outcome, the return value of cosim_run */
#define COSIM_COMPLETED 0
#define COSIM_FMU_ERROR 1
#define COSIM_STOPPED 2
#define COSIM_REFUSED (-1)
#define COSIM_INTERNAL (-2) /* a defect of the library (a caught panic) */
/* CosimResult.status of an fmi3DoStep that set terminateSimulation or earlyReturn */
#define COSIM_STATUS_STEP_ENDED 0x100

typedef int (*cosim_get_real)(void *component, const uint32_t *vr, size_t nvr, double *value);
typedef int (*cosim_set_real)(void *component, const uint32_t *vr, size_t nvr, const double *value);
typedef int (*cosim_do_step)(void *component, double t, double h, int noSetFMUStatePriorToCurrentPoint);
typedef int (*cosim_check)(void *user, size_t first, size_t last);

/* For fmi_version 3 the three functions are fmi3GetFloat64, fmi3SetFloat64 and fmi3DoStep,
 * cast to the types of the fields; the library casts them back before calling them. */
typedef struct {
    const char *name;           /* for messages; NULL or NUL-terminated */
    void *component;            /* fmi2Component or fmi3Instance, not NULL */
    cosim_get_real get_real;    /* the FMU's fmi2GetReal (or fmi3GetFloat64), not NULL */
    cosim_set_real set_real;    /* fmi2SetReal (or fmi3SetFloat64), not NULL */
    cosim_do_step do_step;      /* fmi2DoStep (or fmi3DoStep), not NULL */
    const uint32_t *readable;   /* value references a get may name (the Real variables) */
    size_t n_readable;
    const uint32_t *writable;   /* value references a set may name (Real inputs, tunable parameters) */
    size_t n_writable;
    uint32_t fmi_version;       /* 2 or 3 */
} CosimFmu;

typedef struct {
    uint32_t kind;              /* COSIM_OP_GET or COSIM_OP_SET */
    uint32_t fmu;               /* index into CosimWiring.fmus */
    const uint32_t *vrs;        /* n value references, n >= 1 */
    size_t n;
    size_t column;              /* row[column .. column + n) is read or written; column + n <= row_len */
} CosimOp;

typedef struct {
    const CosimFmu *fmus;       /* n_fmus >= 1 */
    size_t n_fmus;
    const CosimOp *ops;
    size_t n_ops;
    size_t row_ops;             /* the first row_ops ops fill a row (made at the last point too) */
    size_t row_len;             /* doubles per row, >= 1 */
} CosimWiring;

typedef struct {
    double *rows;               /* n_rows x row_len doubles, row-major */
    size_t n_rows;              /* >= 1 */
    size_t row_len;             /* == CosimWiring.row_len */
    const double *times;        /* t_k, finite; n_times == n_rows */
    size_t n_times;
    const double *steps;        /* step from t_k, finite and > 0; n_steps == n_rows - 1 */
    size_t n_steps;
    cosim_check check;          /* optional */
    void *check_user;
    size_t check_every;         /* >= 1 when check != NULL */
} CosimRun;

typedef struct {
    int32_t outcome;
    uint32_t fmu;               /* COSIM_FMU_ERROR: the FMU's index */
    uint32_t function;          /* COSIM_FMU_ERROR: COSIM_FN_* */
    int32_t status;             /* COSIM_FMU_ERROR: the fmi2Status it returned */
    size_t point;               /* k where the loop stopped, or n_rows - 1 (not for COSIM_REFUSED) */
    double time;                /* times[point] */
    char message[256];          /* NUL-terminated UTF-8; empty when completed */
} CosimResult;

uint32_t cosim_abi_version(void);
/* sizeof of CosimFmu (0), CosimOp (1), CosimWiring (2), CosimRun (3), CosimResult (4); else 0 */
size_t cosim_struct_size(uint32_t which);
/* Fills *result and returns result->outcome; with result == NULL returns COSIM_REFUSED. */
int32_t cosim_run(const CosimWiring *wiring, const CosimRun *run, CosimResult *result);

#endif
