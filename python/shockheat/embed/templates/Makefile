CC ?= cc
CFLAGS ?= -O2
@M@_example: @M@_example.c @M@.c @M@.h
	$(CC) $(CFLAGS) -o $@ @M@_example.c @M@.c -lm
lib@M@.so: @M@.c @M@.h
	$(CC) $(CFLAGS) -fPIC -shared -o $@ @M@.c -lm
