/* The duties of the first update's torques at the initial state: reads the
 * initial state and a reading from standard input (as pipe_board.h's first
 * two lines), calls wip_init, wip_update and wip_duties at the measured
 * supply given as the argument, and prints wip_duties's status, the torques
 * and the duties. */
#include <stdio.h>
#include <stdlib.h>
#include "wip_firmware.h"

int main(int argc, char **argv) {
  double value[7], g[3], a[3];
  long long init_counts[2], counts[2];
  int fresh, k, status;
  wip_real state[7], duties[2];
  int64_t encoders[2];
  wip_reading reading;
  wip_output output;
  if (argc != 2) {
    return 2;
  }
  if (scanf("%lf %lf %lf %lf %lf %lf %lf %lld %lld", &value[0], &value[1], &value[2],
            &value[3], &value[4], &value[5], &value[6], &init_counts[0],
            &init_counts[1]) != 9 ||
      scanf("%lf %lf %lf %lf %lf %lf %lld %lld %d", &g[0], &g[1], &g[2], &a[0], &a[1], &a[2],
            &counts[0], &counts[1], &fresh) != 9) {
    return 2;
  }
  for (k = 0; k < 7; k++) {
    state[k] = (wip_real)value[k];
  }
  encoders[0] = init_counts[0];
  encoders[1] = init_counts[1];
  if (wip_duties(state, 7.0, duties) != WIP_NOT_INITIALISED) {
    return 3;
  }
  if (wip_init(state, encoders) != WIP_OK) {
    return 3;
  }
  for (k = 0; k < 3; k++) {
    reading.gyro[k] = (wip_real)g[k];
    reading.accelerometer[k] = (wip_real)a[k];
  }
  reading.encoder_counts[0] = counts[0];
  reading.encoder_counts[1] = counts[1];
  reading.imu_fresh = fresh;
  if (wip_update(&reading, (wip_real)WIP_SAMPLE_PERIOD, &output) != WIP_OK) {
    return 3;
  }
  status = wip_duties(output.torques, (wip_real)strtod(argv[1], NULL), duties);
  printf("%d %.17g %.17g %.17g %.17g\n", status, (double)output.torques[0],
         (double)output.torques[1], (double)duties[0], (double)duties[1]);
  return 0;
}
