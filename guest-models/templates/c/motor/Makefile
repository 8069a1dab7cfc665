# `make test`: the native checks of model.c on this machine (gcc or any C
# compiler as $CC). The component itself is built by `vehron model build .`.
CC ?= cc
WORLD = motor_model
SDK = vendor/vehron

test:
	@mkdir -p target
	$(CC) -std=c11 -O2 -Wall -Wextra -I$(SDK) -I$(SDK)/gen/$(WORLD) \
		model.c $(SDK)/vehron_sdk.c tests/test_model.c -lm -o target/test_model
	./target/test_model

.PHONY: test
