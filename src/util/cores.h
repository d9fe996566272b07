/* cores.h: the cores a run may use -> how many threads each part starts.
 *
 * One count of free cores for the whole process, like make's jobserver: the
 * thread that calls cores_init holds one core; the pipeline's workers each
 * hold one while they run a task; a stage that can spread over more threads
 * (frame encoders, figure formats, the two sweep directions) takes only the
 * cores that are free at that moment and gives them back when done, instead
 * of starting a thread per online CPU on top of the busy workers.
 *
 *   int extra = cores_take(want - 1);   the calling thread is the first core
 *   ... start `extra` helper threads, join them ...
 *   cores_give(extra);
 *
 * Without cores_init (a test, a bench program) the budget is the online CPUs
 * with the caller holding one.  Thread-safe. */
#ifndef CP_CORES_H
#define CP_CORES_H

/* Set the budget to n cores (n <= 0: the online CPUs), the calling thread
 * holding one of them.  Call before any other thread takes cores. */
void cores_init(int n);

/* The budget (cores_init's n, or the online CPUs). */
int cores_total(void);

/* Take up to max of the cores free now (max <= 0: none); never waits.
 * Returns how many were taken (0..max); give exactly that many back. */
int cores_take(int max);

/* Take one core, waiting until one is free (a worker before its next task). */
void cores_take_one(void);

/* Give n taken cores back (n <= 0: nothing). */
void cores_give(int n);

#endif
