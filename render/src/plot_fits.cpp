#include "superclothoid/render/plot_fits.h"
