/* mpctune reference runtime controller (see mpctune_runtime.h). */
#include "mpctune_runtime.h"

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

void mpctune_start(const mpctune_params* p, mpctune_state* s, const mpctune_real* x,
                   mpctune_real torque_Nm) {
  int i;
  for (i = 0; i < p->n; ++i) s->x_prev[i] = x[i];
  s->u = torque_Nm;
  s->applied_prev = torque_Nm;
  s->estimate = 0; /* z_0 = L x_0, so d_hat_0 = 0 */
  s->steps = 0;
}

/* The observer of eq. 18 in its estimate form. With d_hat_k = L x_k - z_k, eq. 18 gives
 *   d_hat_k = d_hat_(k-1) + L (x_k - A_d x_(k-1) - B_d u_(k-1) - E_d d_hat_(k-1)),
 * the same numbers in exact arithmetic. It avoids the difference of the two large terms L x
 * and z (about 640 N m at 3000 rpm), which costs a float most of its digits, and it forms
 * x_k - A_d x_(k-1) as (x_k - x_(k-1)) + (I - A_d) x_(k-1), whose parts are small. */
static void update_estimate(const mpctune_params* p, mpctune_state* s, const mpctune_real* x) {
  const int n = p->n;
  mpctune_real innovation = 0;
  int r, c;
  for (r = 0; r < n; ++r) {
    mpctune_real e = (x[r] - s->x_prev[r]) - p->bd[r] * s->applied_prev - p->ed[r] * s->estimate;
    for (c = 0; c < n; ++c) {
      const mpctune_real identity = r == c ? 1 : 0;
      e += (identity - p->ad[r * n + c]) * s->x_prev[c];
    }
    innovation += p->observer_gain[r] * e;
  }
  s->estimate += innovation;
}

mpctune_real mpctune_step(const mpctune_params* p, mpctune_state* s, mpctune_real w,
                          const mpctune_real* x, mpctune_real y) {
  const int n = p->n;
  const mpctune_real comp = compensation(p);
  mpctune_real du = p->ky * w - p->kx[n] * y;
  mpctune_real applied, d_hat = 0;
  int i;
  if (p->use_observer) {
    if (s->steps > 0) update_estimate(p, s, x);
    d_hat = s->estimate;
  }
  for (i = 0; i < n; ++i) du -= p->kx[i] * (x[i] - s->x_prev[i]); /* eq. 12 */
  s->u += du;
  applied = s->u - comp * d_hat;
  if (p->torque_limit_Nm > 0 && (applied > p->torque_limit_Nm || applied < -p->torque_limit_Nm)) {
    applied = applied > 0 ? p->torque_limit_Nm : -p->torque_limit_Nm;
    s->u = applied + comp * d_hat; /* anti-windup: the integrator follows the clip */
  }
  for (i = 0; i < n; ++i) s->x_prev[i] = x[i];
  s->applied_prev = applied;
  ++s->steps;
  return applied;
}
