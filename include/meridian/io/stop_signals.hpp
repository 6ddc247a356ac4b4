#pragma once
/// \file stop_signals.hpp
/// SIGINT and SIGTERM as a request to stop, for a program that runs until told to (a live solve,
/// a reading loop), with one owner of the process's SIGINT, SIGTERM and SIGHUP handler: the same
/// handler that removes the temporaries of atomic_file.hpp (register_temporary). It decides per
/// signal, so the order in which StopSignals and the atomic files install it does not matter:
///  - while a StopSignals lives, the first SIGINT or SIGTERM is only recorded (an atomic: async-
///    signal-safe); the handler is installed without SA_RESTART, so a blocking read(2) or poll(2)
///    returns EINTR and the program can ask requested() at once;
///  - a second signal while it lives, SIGHUP, or any signal when none lives: the registered
///    temporaries are removed and the signal is raised again with its default action (the process
///    ends as the signal says: status 128 + signal in a shell).
/// A signal that was ignored (SIG_IGN, e.g. under nohup) when the handler was first installed
/// stays ignored.

namespace meridian::inline io {

class StopSignals {
 public:
  /// Installs the handler (once per process) and starts recording; the outermost StopSignals
  /// clears a signal recorded before it.
  StopSignals();
  /// Back to removing the temporaries and ending the process on every signal.
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// A SIGINT or SIGTERM arrived while this lived.
  bool requested() const { return signal() != 0; }
  /// SIGINT or SIGTERM, or 0 if none arrived.
  int signal() const;
  /// The status a shell gives a process the signal ended, 128 + signal() (130 SIGINT, 143
  /// SIGTERM); 0 if none arrived.
  int exit_status() const { return requested() ? 128 + signal() : 0; }
};

}  // namespace meridian::inline io
