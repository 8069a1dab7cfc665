module vehron.local/vehron

go 1.24
