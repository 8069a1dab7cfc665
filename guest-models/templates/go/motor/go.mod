module {{ident}}

go 1.24

// The VEHRON Go SDK lives in ./vehron (its own module, standard library
// only); the replace makes Go read it from there, so nothing is downloaded.
require vehron.local/vehron v0.0.0

replace vehron.local/vehron => ./vehron
