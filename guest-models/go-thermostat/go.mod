module vehron.local/thermostat-go

go 1.24

// The VEHRON Go SDK, read from the repository (no download).
require vehron.local/vehron v0.0.0

replace vehron.local/vehron => ../sdk/go
