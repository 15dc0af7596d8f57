/* mpctune reference runtime controller (see mpctune_runtime.h). Written to pass cppcheck's
 * MISRA C:2012 addon without findings (docs/header.md, "MISRA"). */
#include <stddef.h>

#include "mpctune_runtime.h"

/* No fused multiply-add: each product and sum rounds on its own, as in mpctune's simulation of
 * this source, so that an ECU with FMA (Cortex-M4F, Cortex-A7, PowerPC, x86 with FMA) computes
 * the same bits. gcc ignores the standard pragma, and clang rejects gcc's under -Werror, so
 * clang is tested first (docs/header.md, "Bit-exact arithmetic"). */
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

static mpctune_real dot(const mpctune_real* a, const mpctune_real* b, int n) {
  mpctune_real sum = MPCTUNE_RT_ZERO;
  int i;
  for (i = 0; i < n; ++i) {
    sum += a[i] * b[i];
  }
  return sum;
}

/* B_d^+ E_d: how much of the estimated disturbance the torque can cancel. */
static mpctune_real compensation(const mpctune_params* p) {
  const mpctune_real bb = dot(p->bd, p->bd, p->n);
  return (bb > MPCTUNE_RT_ZERO) ? (dot(p->bd, p->ed, p->n) / bb) : MPCTUNE_RT_ZERO;
}

/* x clamped into [low, high] (written so that a compiler can use min and max instructions). */
static mpctune_real clamp(mpctune_real x, mpctune_real low, mpctune_real high) {
  const mpctune_real below = (x > high) ? high : x;
  return (below < low) ? low : below;
}

/* The torque after the limits: the rate window around the last applied torque, then the torque
 * limits, which win. *u follows a limited torque (anti-windup: the integrator of the incremental
 * law never runs away from what the motor applies). A torque that is not a number (a NaN among
 * the inputs) passes no comparison: the last applied torque is held, and the law goes on from it. */
static mpctune_real limit(const mpctune_params* p, mpctune_state* s, mpctune_real feedforward) {
  const mpctune_real command = s->u - feedforward;
  mpctune_real applied = clamp(command, s->applied - s->step_max, s->applied + s->step_max);
  applied = clamp(applied, p->torque_min_Nm, p->torque_max_Nm);
  if ((applied >= p->torque_min_Nm) && (applied <= p->torque_max_Nm)) {
    if (applied != command) {
      s->u = applied + feedforward;
    }
    s->applied = applied;
  } else {
    applied = s->applied;
    s->u = applied;
  }
  return applied;
}

/* n reals from volatile memory. */
static void load_reals(mpctune_real* to, const volatile mpctune_real* from, int n) {
  int i;
  for (i = 0; i < n; ++i) {
    to[i] = from[i];
  }
}

void mpctune_load(mpctune_params* p, const volatile mpctune_params* calibration) {
  p->format = calibration->format;
  p->n = calibration->n;
  load_reals(p->kx, calibration->kx, MPCTUNE_RT_MAX_N + 1);
  p->ky = calibration->ky;
  load_reals(p->ad, calibration->ad, MPCTUNE_RT_MAX_N * MPCTUNE_RT_MAX_N);
  load_reals(p->bd, calibration->bd, MPCTUNE_RT_MAX_N);
  load_reals(p->ed, calibration->ed, MPCTUNE_RT_MAX_N);
  load_reals(p->observer_gain, calibration->observer_gain, MPCTUNE_RT_MAX_N);
  p->use_observer = calibration->use_observer;
  p->sample_time_s = calibration->sample_time_s;
  p->torque_min_Nm = calibration->torque_min_Nm;
  p->torque_max_Nm = calibration->torque_max_Nm;
  p->torque_rate_max_Nm_per_s = calibration->torque_rate_max_Nm_per_s;
  p->measured = calibration->measured;
  load_reals(p->cm, calibration->cm, MPCTUNE_RT_MAX_N * MPCTUNE_RT_MAX_N);
  load_reals(p->estimator_gain, calibration->estimator_gain, (MPCTUNE_RT_MAX_N + 1) * MPCTUNE_RT_MAX_N);
  load_reals(p->estimator_start, calibration->estimator_start, MPCTUNE_RT_MAX_N * (MPCTUNE_RT_MAX_N + 1));
}

/* Row `point` of a table of rows of `size` entries into to[0 .. size - 1], zeros after it up to
 * `capacity`; all zeros without a table. */
static void copy_row(mpctune_real* to, int capacity, const mpctune_real* table, int point, int size) {
  int i;
  for (i = 0; i < capacity; ++i) {
    to[i] = ((table != NULL) && (i < size)) ? table[(point * size) + i] : MPCTUNE_RT_ZERO;
  }
}

int mpctune_select(mpctune_params* p, int point, int points, int n, const mpctune_real* kx_table,
                   const mpctune_real* ky_table, const mpctune_real* ad_table, const mpctune_real* bd_table,
                   const mpctune_real* ed_table, const mpctune_real* l_table) {
  int result = -1;
  if ((p != NULL) && (point >= 0) && (point < points) && (n >= 1) && (n <= MPCTUNE_RT_MAX_N) && (kx_table != NULL) &&
      (ky_table != NULL) && (ad_table != NULL) && (bd_table != NULL) && (ed_table != NULL)) {
    p->format = MPCTUNE_RT_FORMAT;
    p->n = n;
    copy_row(p->kx, MPCTUNE_RT_MAX_N + 1, kx_table, point, n + 1);
    p->ky = ky_table[point];
    copy_row(p->ad, MPCTUNE_RT_MAX_N * MPCTUNE_RT_MAX_N, ad_table, point, n * n);
    copy_row(p->bd, MPCTUNE_RT_MAX_N, bd_table, point, n);
    copy_row(p->ed, MPCTUNE_RT_MAX_N, ed_table, point, n);
    copy_row(p->observer_gain, MPCTUNE_RT_MAX_N, l_table, point, n);
    result = 0;
  }
  return result;
}

/* Whether p's fields are ones mpctune_start runs with. */
static int valid(const mpctune_params* p) {
  return ((p->format == MPCTUNE_RT_FORMAT) && (p->n >= 1) && (p->n <= MPCTUNE_RT_MAX_N) && (p->measured >= 0) &&
          (p->measured <= p->n) && (p->torque_min_Nm <= p->torque_max_Nm) && (p->sample_time_s > MPCTUNE_RT_ZERO) &&
          (p->torque_rate_max_Nm_per_s > MPCTUNE_RT_ZERO))
             ? 1
             : 0;
}

int mpctune_start(const mpctune_params* p, mpctune_state* s, const mpctune_real* x, mpctune_real torque_Nm) {
  int result = -1;
  s->n = 0;
  if (valid(p) != 0) {
    const int n = p->n;
    const int m = p->measured;
    int i;
    for (i = 0; i < n; ++i) {
      if (m > 0) { /* the estimate ESTIMATOR_START [z; torque], which the first step takes as its prior */
        int c;
        mpctune_real sum = p->estimator_start[(i * (m + 1)) + m] * torque_Nm;
        for (c = 0; c < m; ++c) {
          sum += p->estimator_start[(i * (m + 1)) + c] * x[c];
        }
        s->x_prev[i] = sum;
        s->predicted[i] = sum;
      } else {
        s->x_prev[i] = x[i];
        s->predicted[i] = MPCTUNE_RT_ZERO; /* so that a first step at x finds no innovation */
      }
    }
    s->u = torque_Nm;
    s->estimate = MPCTUNE_RT_ZERO; /* z_0 = L x_0, so d_hat_0 = 0 */
    s->compensation = compensation(p);
    s->a_minus_1 = p->ad[0] - MPCTUNE_RT_ONE;
    s->step_max = p->torque_rate_max_Nm_per_s * p->sample_time_s;
    s->error = MPCTUNE_RT_ZERO;
    s->applied = torque_Nm;
    s->measured = m;
    s->n = n;
    result = 0;
  }
  return result;
}

/* The observer of eq. 18 in its estimate form. With d_hat_k = L x_k - z_k, eq. 18 gives
 *   d_hat_(k+1) = d_hat_k + L (x_(k+1) - x_k - p_k),  p_k = (A_d - I) x_k + B_d u_k + E_d d_hat_k,
 * the same numbers as the z-form in exact arithmetic. It never subtracts the two large terms
 * L x and z (about 640 N m at 3000 rpm with L = 2), which costs a float most of its digits:
 * the predicted change p_k and the measured change x_(k+1) - x_k are both small. */

/* The first-order plant (the shaft) written out: the general code below without its loops,
 * since this runs every sample. */
static mpctune_real step_first_order(const mpctune_params* p, mpctune_state* s, mpctune_real w, mpctune_real x,
                                     mpctune_real y) {
  const mpctune_real dx = x - s->x_prev[0];
  const mpctune_real d_hat =
      (p->use_observer != 0) ? (s->estimate + (p->observer_gain[0] * (dx - s->predicted[0]))) : MPCTUNE_RT_ZERO;
  mpctune_real applied;
  s->u += ((p->ky * w) - (p->kx[1] * y)) - (p->kx[0] * dx); /* eq. 12 */
  applied = limit(p, s, s->compensation * d_hat);
  /* Without an observer d_hat stays 0 and these two lines are harmless. */
  s->estimate = d_hat;
  s->predicted[0] = ((s->a_minus_1 * x) + (p->bd[0] * applied)) + (p->ed[0] * d_hat);
  s->x_prev[0] = x;
  return applied;
}

static mpctune_real step_general(const mpctune_params* p, mpctune_state* s, mpctune_real w, const mpctune_real* x,
                                 mpctune_real y) {
  const int n = s->n;
  mpctune_real du;
  mpctune_real applied;
  mpctune_real d_hat = MPCTUNE_RT_ZERO;
  int r;
  if (p->use_observer != 0) {
    mpctune_real innovation = MPCTUNE_RT_ZERO;
    for (r = 0; r < n; ++r) {
      innovation += p->observer_gain[r] * ((x[r] - s->x_prev[r]) - s->predicted[r]);
    }
    s->estimate += innovation;
    d_hat = s->estimate;
  }
  du = (p->ky * w) - (p->kx[n] * y);
  for (r = 0; r < n; ++r) {
    du -= p->kx[r] * (x[r] - s->x_prev[r]); /* eq. 12 */
  }
  s->u += du;
  applied = limit(p, s, s->compensation * d_hat);
  if (p->use_observer != 0) {
    for (r = 0; r < n; ++r) {
      mpctune_real change = ((p->bd[r] * applied) + (p->ed[r] * d_hat)) - x[r];
      int c;
      for (c = 0; c < n; ++c) {
        change += p->ad[(r * n) + c] * x[c];
      }
      s->predicted[r] = change;
    }
  }
  for (r = 0; r < n; ++r) {
    s->x_prev[r] = x[r];
  }
  return applied;
}

/* With an estimator: the prior in s->predicted and s->estimate corrected by the measured z, the
 * law on the estimate, and the next prior from the torque applied. */
static mpctune_real step_estimated(const mpctune_params* p, mpctune_state* s, mpctune_real w, const mpctune_real* z,
                                   mpctune_real y) {
  const int n = s->n;
  const int m = s->measured; /* as mpctune_start checked it */
  mpctune_real du;
  mpctune_real applied;
  mpctune_real d_hat = s->estimate;
  int r;
  int c;
  int row = 0; /* the first entry of row r */
  for (r = 0; r < m; ++r) {
    s->innovation[r] = z[r] - dot(&p->cm[row], s->predicted, n);
    row += n;
  }
  row = 0;
  for (r = 0; r < n; ++r) { /* the prior becomes the estimate, in place */
    s->predicted[r] += dot(&p->estimator_gain[row], s->innovation, m);
    row += m;
  }
  d_hat += dot(&p->estimator_gain[row], s->innovation, m); /* the last row, the disturbance's */
  du = (p->ky * w) - (p->kx[n] * y);
  for (r = 0; r < n; ++r) {
    du -= p->kx[r] * (s->predicted[r] - s->x_prev[r]); /* eq. 12 */
  }
  s->u += du;
  applied = limit(p, s, (p->use_observer != 0) ? (s->compensation * d_hat) : MPCTUNE_RT_ZERO);
  for (r = 0; r < n; ++r) {
    s->x_prev[r] = s->predicted[r];
  }
  row = 0;
  for (r = 0; r < n; ++r) { /* the next prior, from the estimate now in x_prev */
    mpctune_real prior = (p->bd[r] * applied) + (p->ed[r] * d_hat);
    for (c = 0; c < n; ++c) {
      prior += p->ad[row + c] * s->x_prev[c];
    }
    s->predicted[r] = prior;
    row += n;
  }
  s->estimate = d_hat;
  return applied;
}

mpctune_real mpctune_step(const mpctune_params* p, mpctune_state* s, mpctune_real w, const mpctune_real* x,
                          mpctune_real y) {
  mpctune_real applied = MPCTUNE_RT_ZERO;  /* for a state that mpctune_start refused (n = 0) */
  if ((s->n == 1) && (s->measured == 0)) { /* the shaft, first: it runs every sample */
    applied = step_first_order(p, s, w, x[0], y);
  } else if ((s->n > 0) && (s->measured > 0)) {
    applied = step_estimated(p, s, w, x, y);
  } else if (s->n > 1) {
    applied = step_general(p, s, w, x, y);
  } else {
    /* not started: no torque */
  }
  if (s->n > 0) {
    s->error = w - y;
  }
  return applied;
}
