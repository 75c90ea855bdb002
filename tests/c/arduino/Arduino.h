/*
 * A tiny stand-in for the Arduino API, enough to compile-check and run a sketch on a PC
 * (tests/test_generate_arduino.py). Not Arduino's header: only the names the example uses,
 * with the same types. The test's main() (sketch_main.cpp) drives time and the pins.
 */
#ifndef ARDUINO_STUB_H
#define ARDUINO_STUB_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define HIGH 0x1
#define LOW 0x0
#define INPUT 0x0
#define OUTPUT 0x1
#define A0 14

void pinMode(uint8_t pin, uint8_t mode);
void digitalWrite(uint8_t pin, uint8_t value);
int digitalRead(uint8_t pin);
int analogRead(uint8_t pin);
unsigned long millis(void);
long random(long howbig);
void randomSeed(unsigned long seed);

void setup(void);
void loop(void);

#endif
