/* mpctune reference runtime controller (see mpctune_runtime.h). */
#include "mpctune_runtime.h"

#define MPCTUNE_ABS(v) ((v) < 0 ? -(v) : (v))

static mpctune_real dot(const mpctune_real* a, const mpctune_real* b, int n) {
  mpctune_real sum = 0;
  int i;
  for (i = 0; i < n; ++i) sum += a[i] * b[i];
  return sum;
}

/* B_d^+ E_d: how much of the estimated disturbance the torque can cancel. */
static mpctune_real compensation(const mpctune_params* p) {
  const mpctune_real bb = dot(p->bd, p->bd, p->n);
  return bb > 0 ? dot(p->bd, p->ed, p->n) / bb : 0;
}

int mpctune_start(const mpctune_params* p, mpctune_state* s, const mpctune_real* x,
                  mpctune_real torque_Nm) {
  int i;
  s->n = 0;
  if (p->n < 1 || p->n > MPCTUNE_RT_MAX_N) return -1;
  for (i = 0; i < p->n; ++i) {
    s->x_prev[i] = x[i];
    s->predicted[i] = 0; /* so that a first step at x finds no innovation: d_hat_0 = 0 */
  }
  s->u = torque_Nm;
  s->estimate = 0; /* z_0 = L x_0, so d_hat_0 = 0 */
  s->compensation = compensation(p);
  s->a_minus_1 = p->ad[0] - 1;
  s->n = p->n;
  return 0;
}

/* The observer of eq. 18 in its estimate form. With d_hat_k = L x_k - z_k, eq. 18 gives
 *   d_hat_(k+1) = d_hat_k + L (x_(k+1) - x_k - p_k),  p_k = (A_d - I) x_k + B_d u_k + E_d d_hat_k,
 * the same numbers as the z-form in exact arithmetic. It never subtracts the two large terms
 * L x and z (about 640 N m at 3000 rpm with L = 2), which costs a float most of its digits:
 * the predicted change p_k and the measured change x_(k+1) - x_k are both small. */

/* The first-order plant (the shaft) written out: the general code below without its loops,
 * since this runs every sample. */
static mpctune_real step_first_order(const mpctune_params* p, mpctune_state* s, mpctune_real w,
                                     mpctune_real x, mpctune_real y) {
  const mpctune_real dx = x - s->x_prev[0];
  const mpctune_real d_hat = p->use_observer ? s->estimate + p->observer_gain[0] * (dx - s->predicted[0]) : 0;
  mpctune_real applied;
  s->u += p->ky * w - p->kx[1] * y - p->kx[0] * dx; /* eq. 12 */
  applied = s->u - s->compensation * d_hat;
  if (p->torque_limit_Nm > 0 && MPCTUNE_ABS(applied) > p->torque_limit_Nm) {
    applied = applied > 0 ? p->torque_limit_Nm : -p->torque_limit_Nm;
    s->u = applied + s->compensation * d_hat; /* anti-windup: the integrator follows the clip */
  }
  /* Without an observer d_hat stays 0 and these two lines are harmless. */
  s->estimate = d_hat;
  s->predicted[0] = s->a_minus_1 * x + p->bd[0] * applied + p->ed[0] * d_hat;
  s->x_prev[0] = x;
  return applied;
}

mpctune_real mpctune_step(const mpctune_params* p, mpctune_state* s, mpctune_real w,
                          const mpctune_real* x, mpctune_real y) {
  const int n = s->n;  /* 0 unless mpctune_start accepted p */
  mpctune_real du, applied, d_hat = 0;
  int r, c;
  if (n == 1) return step_first_order(p, s, w, x[0], y);
  if (n < 1) return 0;
  if (p->use_observer) {
    mpctune_real innovation = 0;
    for (r = 0; r < n; ++r) innovation += p->observer_gain[r] * ((x[r] - s->x_prev[r]) - s->predicted[r]);
    s->estimate += innovation;
    d_hat = s->estimate;
  }
  du = p->ky * w - p->kx[n] * y;
  for (r = 0; r < n; ++r) du -= p->kx[r] * (x[r] - s->x_prev[r]); /* eq. 12 */
  s->u += du;
  applied = s->u - s->compensation * d_hat;
  if (p->torque_limit_Nm > 0 && MPCTUNE_ABS(applied) > p->torque_limit_Nm) {
    applied = applied > 0 ? p->torque_limit_Nm : -p->torque_limit_Nm;
    s->u = applied + s->compensation * d_hat; /* anti-windup: the integrator follows the clip */
  }
  if (p->use_observer) {
    for (r = 0; r < n; ++r) {
      mpctune_real change = p->bd[r] * applied + p->ed[r] * d_hat - x[r];
      for (c = 0; c < n; ++c) change += p->ad[r * n + c] * x[c];
      s->predicted[r] = change;
    }
  }
  for (r = 0; r < n; ++r) s->x_prev[r] = x[r];
  return applied;
}
