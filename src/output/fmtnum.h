/* Fast fixed-point number formatting for the streamed CSV outputs (trajectory.csv,
 * lines.csv): the same bytes as printf's "%.Nf", without its exact decimal conversion
 * (which was most of a logged run's time). */
#ifndef CS_FMTNUM_H
#define CS_FMTNUM_H

/* The longest "%.9f" of a double: 309 integer digits of 1.8e308, ".", 9 digits, sign. */
#define CS_FMT_FIXED_MAX 321

/* "%.<prec>f" of v into p (room for CS_FMT_FIXED_MAX + 1 bytes), NUL-terminated, byte for
 * byte what snprintf gives (negative zero and values that round to zero keep their '-',
 * NaN and infinities as printf writes them). prec 0..9 is done here; a value whose scaled
 * fraction lies within 1e-6 of a rounding tie, or too large for that guard to be exact
 * (|v| 10^prec >= 1e9), and any other prec go through snprintf. Returns the length. */
int cs_fmt_fixed(char *p, double v, int prec);
#endif
