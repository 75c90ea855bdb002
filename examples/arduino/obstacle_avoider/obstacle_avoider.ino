// The spec's obstacle-avoiding robot on an Arduino, from the generated C.
//
// obstacle_avoider.h / obstacle_avoider.c beside this sketch are generated, never edited:
//   fsm-engine generate machines/obstacle_avoider.yaml --lang c -o examples/arduino/obstacle_avoider
// (the test suite runs the same command with --check, so they cannot go stale).
//
// Wiring (change the pin numbers to yours):
// - IR obstacle module OUT -> pin 2. It is active low: LOW = obstacle, as the machine's
//   encoding says (raw 0 = obstacle), so the pin's reading is decoded by the generated code.
// - Two H-bridge motor drivers (one L298N, or two channels of one), IN1/IN2 per motor:
//   IN1 HIGH, IN2 LOW = forward; IN1 LOW, IN2 HIGH = reverse; both LOW = stop.

#include "obstacle_avoider.h"

static const uint8_t IR_PIN = 2;
static const uint8_t LEFT_IN1 = 5;
static const uint8_t LEFT_IN2 = 6;
static const uint8_t RIGHT_IN1 = 9;
static const uint8_t RIGHT_IN2 = 10;

static obstacle_avoider_machine robot;
static unsigned long next_tick_ms;

static void drive(uint8_t in1, uint8_t in2, bool forward, bool reverse)
{
    digitalWrite(in1, forward ? HIGH : LOW);
    digitalWrite(in2, reverse ? HIGH : LOW);
}

static void apply(const obstacle_avoider_outputs *out)
{
    drive(LEFT_IN1, LEFT_IN2, out->Left_motor == obstacle_avoider_out_Left_motor__Forward,
          out->Left_motor == obstacle_avoider_out_Left_motor__Reverse);
    drive(RIGHT_IN1, RIGHT_IN2, out->Right_motor == obstacle_avoider_out_Right_motor__Forward,
          out->Right_motor == obstacle_avoider_out_Right_motor__Reverse);
}

// Rnd_num_generator: a uniform index into the source's values (0 or 1: turn right or left).
static int32_t draw(void *ctx, int32_t source)
{
    (void)ctx;
    return (int32_t)random((long)obstacle_avoider_random_value_counts[source]);
}

void setup()
{
    pinMode(IR_PIN, INPUT);
    pinMode(LEFT_IN1, OUTPUT);
    pinMode(LEFT_IN2, OUTPUT);
    pinMode(RIGHT_IN1, OUTPUT);
    pinMode(RIGHT_IN2, OUTPUT);
    randomSeed((unsigned long)analogRead(A0));  // an unconnected analog pin is noise
    obstacle_avoider_init(&robot);
    apply(&robot.outputs);
    next_tick_ms = millis() + obstacle_avoider_TICK_MS;
}

void loop()
{
    // One tick every 100 ms, by absolute deadlines: a late tick does not shift the next one.
    if ((long)(millis() - next_tick_ms) < 0) {
        return;
    }
    next_tick_ms += obstacle_avoider_TICK_MS;
    obstacle_avoider_inputs in;
    if (!obstacle_avoider_decode_Obstacle_detector((int32_t)digitalRead(IR_PIN),
                                                   &in.Obstacle_detector)
        || obstacle_avoider_step(&robot, &in, draw, NULL) != obstacle_avoider_OK) {
        apply(&obstacle_avoider_safe_outputs);  // a reading outside 0/1: stop, as run does
        return;
    }
    apply(&robot.outputs);
}
