// MuJoCo's C loop with the same computed-torque control as postgrasp's
// benches/simulation.rs step: tau = ID(q, v, kp (q0 - q) - kd v) by mj_inverse,
// applied as qfrc_applied, then mj_step; the arm holding the box, the table in
// the scene. Prints the median over 21 repeats of 10000 steps, in ns per step.
#include <mujoco/mujoco.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e9 + t.tv_nsec;
}

static int cmp(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

int main(int argc, char** argv) {
  char err[1000];
  mjModel* m = mj_loadXML(argv[1], NULL, err, sizeof err);
  if (!m) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  mjData* d = mj_makeData(m);
  const double q0[7] = {-0.08000397926829805, -0.9999781166910306, -1.189968899785275, 1.9400238130755056,
                        0.6699952259595108, 1.030009435085784, -0.4999997247485215};
  const double kp = 400.0, kd = 40.0;
  double reps[21];
  for (int r = 0; r < 21; r++) {
    mj_resetData(m, d);
    memcpy(d->qpos, q0, sizeof q0);
    mj_forward(m, d);
    double t0 = now();
    const int n = 10000;
    for (int k = 0; k < n; k++) {
      for (int i = 0; i < 7; i++) d->qacc[i] = kp * (q0[i] - d->qpos[i]) - kd * d->qvel[i];
      mj_inverse(m, d);
      memcpy(d->qfrc_applied, d->qfrc_inverse, 7 * sizeof(double));
      mj_step(m, d);
    }
    reps[r] = (now() - t0) / n;
  }
  qsort(reps, 21, sizeof(double), cmp);
  printf("mujoco_step_with_computed_torque_ns %.1f\n", reps[10]);
  printf("mujoco_version %s\n", mj_versionString());
  mj_deleteData(d);
  mj_deleteModel(m);
  return 0;
}
