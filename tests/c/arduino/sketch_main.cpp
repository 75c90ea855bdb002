// Runs an Arduino sketch on a PC against the stub Arduino.h: the IR pin reads an obstacle
// between 4.0 s and 4.2 s, random() always turns right; every pin change is printed as
// "<ms> <pin> <value>", so the test can check the motors follow the machine.
#include <cstdio>
#include "Arduino.h"

static unsigned long now_ms;
static uint8_t pins[32];

void pinMode(uint8_t, uint8_t) {}
void digitalWrite(uint8_t pin, uint8_t value)
{
    if (pins[pin] != value) std::printf("%lu %u %u\n", now_ms, pin, value);
    pins[pin] = value;
}
int digitalRead(uint8_t) { return now_ms >= 4000 && now_ms < 4200 ? LOW : HIGH; }
int analogRead(uint8_t) { return 0; }
unsigned long millis(void) { return now_ms; }
long random(long) { return 0; }
void randomSeed(unsigned long) {}

int main()
{
    setup();
    for (now_ms = 0; now_ms <= 7000; now_ms++) loop();
    return 0;
}
