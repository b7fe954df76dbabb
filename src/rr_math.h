/* rr_math.h: constants that strict C11 <math.h> does not define. */
#ifndef ROOTLESS_RR_MATH_H
#define ROOTLESS_RR_MATH_H

#define RR_PI 3.14159265358979323846

#endif
