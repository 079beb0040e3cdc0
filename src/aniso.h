/* aniso.h: the whole libaniso API in one include. */
#ifndef ANISO_H
#define ANISO_H

#include "error.h"
#include "rng.h"
#include "outfile.h"
#include "pointset.h"
#include "sampler.h"
#include "transform.h"
#include "spectrum.h"
#include "nufft.h"
#include "profile.h"
#include "fit.h"
#include "image.h"
#include "integrand.h"
#include "variance.h"
#include "verify.h"

#endif
