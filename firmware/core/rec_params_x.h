/* Includes the parameter X-macro table. The Arduino builder copies only .c/.cpp/.h files of
 * a sketch, so the sketch's copy of rec_params.def is named rec_params_def.h (made by
 * sync_core.sh / the arduino_sync_core target). No include guard: included many times. */
#ifdef ARDUINO
#include "rec_params_def.h"
#else
#include "rec_params.def"
#endif
