! Fortran bindings of the tetmesh C API (capi/include/tetmesh.h).
!
! The interfaces bind straight onto the C symbols with bind(C, name="tetmesh_..."): no name
! mangling, no generated include files. Handles are type(c_ptr) wrapped in derived types.
! Arrays are passed as assumed-size dummies (xyz(3,*), tets(4,*)): same memory layout as C,
! no copies. Meshes made here use index base 1 (tetmesh_read switches the handle to base 1).
!
! Every wrapper takes an optional "stat": it receives the tetmesh_status (0 ok, > 0 partial
! success, < 0 error). Without "stat" an error ends the program with error stop and the
! library's message (tetmesh_last_error).
module tetmesh
  use, intrinsic :: iso_c_binding
  implicit none
  private

  ! ---- status codes (tetmesh_status) and stop reasons (tetmesh_stop_reason) ----
  integer(c_int), parameter, public :: TETMESH_OK = 0
  integer(c_int), parameter, public :: TETMESH_STOPPED_EARLY = 1
  integer(c_int), parameter, public :: TETMESH_ERROR_INVALID_ARGUMENT = -1
  integer(c_int), parameter, public :: TETMESH_ERROR_INVALID_MESH = -2
  integer(c_int), parameter, public :: TETMESH_ERROR_IO = -3
  integer(c_int), parameter, public :: TETMESH_ERROR_OUT_OF_MEMORY = -4
  integer(c_int), parameter, public :: TETMESH_CANCELLED = -5
  integer(c_int), parameter, public :: TETMESH_ERROR_UNSUPPORTED = -6
  integer(c_int), parameter, public :: TETMESH_ERROR_INTERNAL = -7

  integer(c_int), parameter, public :: TETMESH_STOP_CONVERGED = 0
  integer(c_int), parameter, public :: TETMESH_STOP_NO_IMPROVEMENT = 1
  integer(c_int), parameter, public :: TETMESH_STOP_CYCLE_LIMIT = 2
  integer(c_int), parameter, public :: TETMESH_STOP_CANCELLED = 3

  ! ---- log levels (tetmesh_log_level): messages with level <= max_level are delivered ----
  integer(c_int), parameter, public :: TETMESH_LOG_ERROR = 0
  integer(c_int), parameter, public :: TETMESH_LOG_WARNING = 1
  integer(c_int), parameter, public :: TETMESH_LOG_INFO = 2
  integer(c_int), parameter, public :: TETMESH_LOG_DEBUG = 3

  ! TETMESH_VERSION_NUMBER of the tetmesh.h this module was written against (major * 10000 +
  ! minor * 100 + patch); fortran/CMakeLists.txt checks at configure time that it matches.
  integer(c_int), parameter, public :: TETMESH_VERSION_NUMBER = 100

  ! ---- handles ----
  type, public :: tetmesh_mesh
    type(c_ptr) :: handle = c_null_ptr
  end type tetmesh_mesh

  type, public :: tetmesh_options
    type(c_ptr) :: handle = c_null_ptr
  end type tetmesh_options

  ! ---- structs: field for field the C layouts of tetmesh.h ----
  type, bind(C), public :: tetmesh_report
    integer(c_size_t) :: struct_size = 0  ! set by the wrapper to c_sizeof(report)
    real(c_double) :: initial_max_cost = 0, final_max_cost = 0
    real(c_double) :: initial_max_wcn = 0, final_max_wcn = 0
    integer(c_int64_t) :: flips_2_3 = 0, flips_3_2 = 0, flips_4_4 = 0
    integer(c_int64_t) :: edge_removals = 0
    integer(c_int64_t) :: boundary_flips = 0
    integer(c_int64_t) :: node_moves = 0
    integer(c_int) :: cycles_run = 0
    integer(c_int) :: stop_reason = 0
    real(c_double) :: seconds = 0
  end type tetmesh_report

  ! Filled by the library and handed to the progress callback.
  type, bind(C), public :: tetmesh_progress
    integer(c_size_t) :: struct_size
    type(c_ptr) :: stage  ! const char*: use tetmesh_c_string(info%stage)
    integer(c_int) :: cycle, cycles
    real(c_double) :: fraction
    real(c_double) :: max_cost
    integer(c_int64_t) :: flips, node_moves
    real(c_double) :: seconds
  end type tetmesh_progress

  type, bind(C), public :: tetmesh_quality_stats
    integer(c_size_t) :: struct_size = 0  ! set by the wrapper to c_sizeof(stats)
    integer(c_int64_t) :: node_count = 0, tet_count = 0
    real(c_double) :: wcn(7) = 0           ! min, p20, p40, median, p60, p80, max
    real(c_double) :: aspect_ratio(7) = 0  ! same order
    real(c_double) :: min_dihedral_deg = 0, max_dihedral_deg = 0
    real(c_double) :: max_cost = 0
    integer(c_int64_t) :: wcn_at_least_2 = 0
    integer(c_int64_t) :: inverted = 0
  end type tetmesh_quality_stats

  ! tetmesh_progress_fn: called on the calling thread; return non-zero to cancel.
  abstract interface
    function tetmesh_progress_callback(info, user_data) bind(C) result(cancel)
      import :: tetmesh_progress, c_ptr, c_int
      type(tetmesh_progress), intent(in) :: info
      type(c_ptr), value :: user_data
      integer(c_int) :: cancel
    end function tetmesh_progress_callback
  end interface
  public :: tetmesh_progress_callback

  ! tetmesh_log_fn: one log line; message is a const char* valid only during the call (copy it
  ! with tetmesh_c_string(message)). Called on the thread that runs tetmesh_optimize.
  abstract interface
    subroutine tetmesh_log_callback(level, message, user_data) bind(C)
      import :: c_int, c_ptr
      integer(c_int), value :: level
      type(c_ptr), value :: message
      type(c_ptr), value :: user_data
    end subroutine tetmesh_log_callback
  end interface
  public :: tetmesh_log_callback

  ! option values are small integers: accept default and 64-bit integers alike
  interface tetmesh_options_set_int
    module procedure options_set_int32, options_set_int64
  end interface tetmesh_options_set_int

  public :: tetmesh_version, tetmesh_version_compatible, tetmesh_set_log_callback
  public :: tetmesh_last_error, tetmesh_status_string, tetmesh_stop_reason_string
  public :: tetmesh_c_string
  public :: tetmesh_create, tetmesh_destroy, tetmesh_read, tetmesh_write
  public :: tetmesh_set_boundary, tetmesh_set_fixed_nodes
  public :: tetmesh_options_create, tetmesh_options_set_int, tetmesh_options_set_real
  public :: tetmesh_options_destroy
  public :: tetmesh_optimize, tetmesh_cost, tetmesh_quality, tetmesh_check
  public :: tetmesh_get_sizes, tetmesh_get_nodes, tetmesh_get_tets
  public :: tetmesh_get_boundary_sizes, tetmesh_get_boundary
  public :: tetmesh_get_fixed_node_count, tetmesh_get_fixed_nodes

  ! ---- the C symbols (private; the module procedures below are the Fortran API) ----
  ! Nullable C pointers are type(c_ptr), value; required arrays are assumed-size.
  interface
    function c_version() bind(C, name="tetmesh_version")
      import :: c_int
      integer(c_int) :: c_version
    end function
    function c_version_compatible(header_version) bind(C, name="tetmesh_version_compatible")
      import :: c_int
      integer(c_int), value :: header_version
      integer(c_int) :: c_version_compatible
    end function
    function c_set_log_callback(mesh, fn, user_data, max_level) &
        bind(C, name="tetmesh_set_log_callback")
      import :: c_ptr, c_funptr, c_int
      type(c_ptr), value :: mesh
      type(c_funptr), value :: fn
      type(c_ptr), value :: user_data
      integer(c_int), value :: max_level
      integer(c_int) :: c_set_log_callback
    end function
    function c_status_string(status) bind(C, name="tetmesh_status_string")
      import :: c_int, c_ptr
      integer(c_int), value :: status
      type(c_ptr) :: c_status_string
    end function
    function c_stop_reason_string(reason) bind(C, name="tetmesh_stop_reason_string")
      import :: c_int, c_ptr
      integer(c_int), value :: reason
      type(c_ptr) :: c_stop_reason_string
    end function
    function c_last_error() bind(C, name="tetmesh_last_error")
      import :: c_ptr
      type(c_ptr) :: c_last_error
    end function
    function c_strlen(s) bind(C, name="strlen")
      import :: c_ptr, c_size_t
      type(c_ptr), value :: s
      integer(c_size_t) :: c_strlen
    end function

    function c_create(out, index_base, nnodes, xyz, ntets, tets, tet_refs) &
        bind(C, name="tetmesh_create")
      import :: c_ptr, c_int, c_int64_t, c_double, c_int32_t
      type(c_ptr), intent(out) :: out
      integer(c_int), value :: index_base
      integer(c_int64_t), value :: nnodes, ntets
      real(c_double), intent(in) :: xyz(*)
      integer(c_int32_t), intent(in) :: tets(*)
      type(c_ptr), value :: tet_refs
      integer(c_int) :: c_create
    end function
    subroutine c_destroy(mesh) bind(C, name="tetmesh_destroy")
      import :: c_ptr
      type(c_ptr), value :: mesh
    end subroutine
    function c_set_index_base(mesh, index_base) bind(C, name="tetmesh_set_index_base")
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      integer(c_int), value :: index_base
      integer(c_int) :: c_set_index_base
    end function
    function c_read(path, out) bind(C, name="tetmesh_read")
      import :: c_char, c_ptr, c_int
      character(kind=c_char), intent(in) :: path(*)
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_read
    end function
    function c_write(mesh, path) bind(C, name="tetmesh_write")
      import :: c_char, c_ptr, c_int
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int) :: c_write
    end function

    function c_set_boundary(mesh, ntri, tri, tags) bind(C, name="tetmesh_set_boundary")
      import :: c_ptr, c_int64_t, c_int32_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: ntri
      integer(c_int32_t), intent(in) :: tri(*)
      type(c_ptr), value :: tags
      integer(c_int) :: c_set_boundary
    end function
    function c_set_fixed_nodes(mesh, n, nodes) bind(C, name="tetmesh_set_fixed_nodes")
      import :: c_ptr, c_int64_t, c_int32_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), value :: n
      integer(c_int32_t), intent(in) :: nodes(*)
      integer(c_int) :: c_set_fixed_nodes
    end function

    function c_options_create(out) bind(C, name="tetmesh_options_create")
      import :: c_ptr, c_int
      type(c_ptr), intent(out) :: out
      integer(c_int) :: c_options_create
    end function
    subroutine c_options_destroy(options) bind(C, name="tetmesh_options_destroy")
      import :: c_ptr
      type(c_ptr), value :: options
    end subroutine
    function c_options_set_int(options, key, value) bind(C, name="tetmesh_options_set_int")
      import :: c_ptr, c_char, c_int64_t, c_int
      type(c_ptr), value :: options
      character(kind=c_char), intent(in) :: key(*)
      integer(c_int64_t), value :: value
      integer(c_int) :: c_options_set_int
    end function
    function c_options_set_real(options, key, value) bind(C, name="tetmesh_options_set_real")
      import :: c_ptr, c_char, c_double, c_int
      type(c_ptr), value :: options
      character(kind=c_char), intent(in) :: key(*)
      real(c_double), value :: value
      integer(c_int) :: c_options_set_real
    end function

    function c_optimize(mesh, options, report, progress, user_data) &
        bind(C, name="tetmesh_optimize")
      import :: c_ptr, c_funptr, c_int
      type(c_ptr), value :: mesh, options, report
      type(c_funptr), value :: progress
      type(c_ptr), value :: user_data
      integer(c_int) :: c_optimize
    end function

    function c_cost(mesh, per_tet, max_cost) bind(C, name="tetmesh_cost")
      import :: c_ptr, c_double, c_int
      type(c_ptr), value :: mesh, per_tet
      real(c_double), intent(out) :: max_cost
      integer(c_int) :: c_cost
    end function
    function c_quality(mesh, stats) bind(C, name="tetmesh_quality")
      import :: c_ptr, tetmesh_quality_stats, c_int
      type(c_ptr), value :: mesh
      type(tetmesh_quality_stats), intent(inout) :: stats
      integer(c_int) :: c_quality
    end function
    function c_check(mesh, bad_tet) bind(C, name="tetmesh_check")
      import :: c_ptr, c_int64_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), intent(out) :: bad_tet
      integer(c_int) :: c_check
    end function

    function c_get_sizes(mesh, nnodes, ntets) bind(C, name="tetmesh_get_sizes")
      import :: c_ptr, c_int64_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), intent(out) :: nnodes, ntets
      integer(c_int) :: c_get_sizes
    end function
    function c_get_nodes(mesh, xyz) bind(C, name="tetmesh_get_nodes")
      import :: c_ptr, c_double, c_int
      type(c_ptr), value :: mesh
      real(c_double), intent(inout) :: xyz(*)
      integer(c_int) :: c_get_nodes
    end function
    function c_get_tets(mesh, tets, refs) bind(C, name="tetmesh_get_tets")
      import :: c_ptr, c_int32_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(inout) :: tets(*)
      type(c_ptr), value :: refs
      integer(c_int) :: c_get_tets
    end function
    function c_get_boundary_sizes(mesh, ntri) bind(C, name="tetmesh_get_boundary_sizes")
      import :: c_ptr, c_int64_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), intent(out) :: ntri
      integer(c_int) :: c_get_boundary_sizes
    end function
    function c_get_boundary(mesh, tris, tags) bind(C, name="tetmesh_get_boundary")
      import :: c_ptr, c_int32_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(inout) :: tris(*)
      type(c_ptr), value :: tags
      integer(c_int) :: c_get_boundary
    end function
    function c_get_fixed_node_count(mesh, n) bind(C, name="tetmesh_get_fixed_node_count")
      import :: c_ptr, c_int64_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int64_t), intent(out) :: n
      integer(c_int) :: c_get_fixed_node_count
    end function
    function c_get_fixed_nodes(mesh, nodes) bind(C, name="tetmesh_get_fixed_nodes")
      import :: c_ptr, c_int32_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(inout) :: nodes(*)
      integer(c_int) :: c_get_fixed_nodes
    end function
  end interface

contains

  ! ---- helpers ----

  ! Copy of a NUL-terminated C string ("" for a null pointer).
  function tetmesh_c_string(ptr) result(str)
    type(c_ptr), intent(in) :: ptr
    character(len=:), allocatable :: str
    character(kind=c_char), pointer :: chars(:)
    integer :: i, n

    if (.not. c_associated(ptr)) then
      str = ""
      return
    end if
    n = int(c_strlen(ptr))
    call c_f_pointer(ptr, chars, [n])
    allocate(character(len=n) :: str)
    do i = 1, n
      str(i:i) = chars(i)
    end do
  end function tetmesh_c_string

  ! Fortran string to C: trailing blanks dropped (fixed-length buffers), NUL appended.
  pure function c_str(str) result(cs)
    character(len=*), intent(in) :: str
    character(kind=c_char, len=len_trim(str) + 1) :: cs
    cs = trim(str) // c_null_char
  end function c_str

  ! Hands status to stat, or stops the program on an error when the caller gave no stat.
  subroutine finish(status, stat)
    integer(c_int), intent(in) :: status
    integer, intent(out), optional :: stat
    character(len=:), allocatable :: msg

    if (present(stat)) then
      stat = int(status)
    else if (status < 0) then
      msg = "tetmesh: " // tetmesh_last_error()
      error stop msg
    end if
  end subroutine finish

  ! ---- version, status, errors ----

  ! TETMESH_VERSION_NUMBER of the loaded library: major * 10000 + minor * 100 + patch.
  integer function tetmesh_version()
    tetmesh_version = int(c_version())
  end function tetmesh_version

  ! .true. when the loaded library can serve a program built against header_version (default:
  ! this module's TETMESH_VERSION_NUMBER): same major, same minor while major is 0, not older.
  logical function tetmesh_version_compatible(header_version)
    integer, intent(in), optional :: header_version
    integer(c_int) :: version

    version = TETMESH_VERSION_NUMBER
    if (present(header_version)) version = int(header_version, c_int)
    tetmesh_version_compatible = c_version_compatible(version) /= 0
  end function tetmesh_version_compatible

  ! Message of the last failed call on this thread ("" if none).
  function tetmesh_last_error() result(msg)
    character(len=:), allocatable :: msg
    msg = tetmesh_c_string(c_last_error())
  end function tetmesh_last_error

  function tetmesh_status_string(status) result(name)
    integer, intent(in) :: status
    character(len=:), allocatable :: name
    name = tetmesh_c_string(c_status_string(int(status, c_int)))
  end function tetmesh_status_string

  function tetmesh_stop_reason_string(reason) result(name)
    integer, intent(in) :: reason
    character(len=:), allocatable :: name
    name = tetmesh_c_string(c_stop_reason_string(int(reason, c_int)))
  end function tetmesh_stop_reason_string

  ! ---- handles and files ----

  ! Mesh from arrays in index base 1; refs (region per tet) optional. No copies are made here.
  subroutine tetmesh_create(mesh, nnodes, xyz, ntets, tets, refs, stat)
    type(tetmesh_mesh), intent(out) :: mesh
    integer(c_int64_t), intent(in) :: nnodes, ntets
    real(c_double), intent(in) :: xyz(3, *)
    integer(c_int32_t), intent(in) :: tets(4, *)
    integer(c_int32_t), intent(in), optional, target :: refs(*)
    integer, intent(out), optional :: stat
    type(c_ptr) :: refs_ptr

    refs_ptr = c_null_ptr
    if (present(refs)) refs_ptr = c_loc(refs(1))
    call finish(c_create(mesh%handle, 1_c_int, nnodes, xyz, ntets, tets, refs_ptr), stat)
  end subroutine tetmesh_create

  subroutine tetmesh_destroy(mesh, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    integer, intent(out), optional :: stat
    call c_destroy(mesh%handle)
    mesh%handle = c_null_ptr
    call finish(TETMESH_OK, stat)
  end subroutine tetmesh_destroy

  ! Reads .mesh .meshb .node/.ele .vtu; the returned handle uses index base 1.
  subroutine tetmesh_read(mesh, path, stat)
    type(tetmesh_mesh), intent(out) :: mesh
    character(len=*), intent(in) :: path
    integer, intent(out), optional :: stat
    integer(c_int) :: status

    status = c_read(c_str(path), mesh%handle)
    if (status >= 0) then
      ! The C reader hands out base 0; Fortran callers count from 1.
      status = c_set_index_base(mesh%handle, 1_c_int)
      if (status < 0) then
        call c_destroy(mesh%handle)
        mesh%handle = c_null_ptr
      end if
    end if
    call finish(status, stat)
  end subroutine tetmesh_read

  subroutine tetmesh_write(mesh, path, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    character(len=*), intent(in) :: path
    integer, intent(out), optional :: stat
    call finish(c_write(mesh%handle, c_str(path)), stat)
  end subroutine tetmesh_write

  ! ---- constraints ----

  subroutine tetmesh_set_boundary(mesh, ntri, tri, tags, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    integer(c_int64_t), intent(in) :: ntri
    integer(c_int32_t), intent(in) :: tri(3, *)
    integer(c_int32_t), intent(in), optional, target :: tags(*)
    integer, intent(out), optional :: stat
    type(c_ptr) :: tags_ptr

    tags_ptr = c_null_ptr
    if (present(tags)) tags_ptr = c_loc(tags(1))
    call finish(c_set_boundary(mesh%handle, ntri, tri, tags_ptr), stat)
  end subroutine tetmesh_set_boundary

  ! Replaces the set of fixed nodes (ids in base 1); n == 0 clears it.
  subroutine tetmesh_set_fixed_nodes(mesh, n, nodes, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    integer(c_int64_t), intent(in) :: n
    integer(c_int32_t), intent(in) :: nodes(*)
    integer, intent(out), optional :: stat
    call finish(c_set_fixed_nodes(mesh%handle, n, nodes), stat)
  end subroutine tetmesh_set_fixed_nodes

  ! ---- options by key (cycles, sweeps, threshold, beta, tolerance, max_ring, ...) ----

  subroutine tetmesh_options_create(options, stat)
    type(tetmesh_options), intent(out) :: options
    integer, intent(out), optional :: stat
    call finish(c_options_create(options%handle), stat)
  end subroutine tetmesh_options_create

  subroutine tetmesh_options_destroy(options, stat)
    type(tetmesh_options), intent(inout) :: options
    integer, intent(out), optional :: stat
    call c_options_destroy(options%handle)
    options%handle = c_null_ptr
    call finish(TETMESH_OK, stat)
  end subroutine tetmesh_options_destroy

  subroutine options_set_int32(options, key, value, stat)
    type(tetmesh_options), intent(inout) :: options
    character(len=*), intent(in) :: key
    integer(c_int32_t), intent(in) :: value
    integer, intent(out), optional :: stat
    call finish(c_options_set_int(options%handle, c_str(key), int(value, c_int64_t)), stat)
  end subroutine options_set_int32

  subroutine options_set_int64(options, key, value, stat)
    type(tetmesh_options), intent(inout) :: options
    character(len=*), intent(in) :: key
    integer(c_int64_t), intent(in) :: value
    integer, intent(out), optional :: stat
    call finish(c_options_set_int(options%handle, c_str(key), value), stat)
  end subroutine options_set_int64

  subroutine tetmesh_options_set_real(options, key, value, stat)
    type(tetmesh_options), intent(inout) :: options
    character(len=*), intent(in) :: key
    real(c_double), intent(in) :: value
    integer, intent(out), optional :: stat
    call finish(c_options_set_real(options%handle, c_str(key), value), stat)
  end subroutine tetmesh_options_set_real

  ! ---- optimization ----

  ! Runs the optimizer. stat gets TETMESH_OK, TETMESH_STOPPED_EARLY (> 0, mesh valid and
  ! improved), TETMESH_CANCELLED (the callback asked to stop; mesh valid, report filled) or an
  ! error. A cancel is the caller's own request, so it never triggers error stop.
  subroutine tetmesh_optimize(mesh, options, report, progress, user_data, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    type(tetmesh_options), intent(in), optional :: options
    type(tetmesh_report), intent(out), optional, target :: report
    procedure(tetmesh_progress_callback), optional :: progress
    type(c_ptr), intent(in), optional :: user_data
    integer, intent(out), optional :: stat
    type(c_ptr) :: options_ptr, report_ptr, data_ptr
    type(c_funptr) :: progress_ptr
    integer(c_int) :: status

    options_ptr = c_null_ptr
    report_ptr = c_null_ptr
    progress_ptr = c_null_funptr
    data_ptr = c_null_ptr
    if (present(options)) options_ptr = options%handle
    if (present(report)) then
      report%struct_size = c_sizeof(report)  ! the library fills only what fits
      report_ptr = c_loc(report)
    end if
    if (present(progress)) progress_ptr = c_funloc(progress)
    if (present(user_data)) data_ptr = user_data

    status = c_optimize(mesh%handle, options_ptr, report_ptr, progress_ptr, data_ptr)
    if (status == TETMESH_CANCELLED .and. .not. present(stat)) status = TETMESH_OK
    call finish(status, stat)
  end subroutine tetmesh_optimize

  ! Per-handle log sink: callback(level, message, user_data) gets the messages with level <=
  ! max_level (default TETMESH_LOG_INFO); without callback the handle is silent again (the
  ! default). Clones (tetmesh_clone) keep the sink.
  subroutine tetmesh_set_log_callback(mesh, callback, max_level, user_data, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    procedure(tetmesh_log_callback), optional :: callback
    integer, intent(in), optional :: max_level
    type(c_ptr), intent(in), optional :: user_data
    integer, intent(out), optional :: stat
    type(c_funptr) :: fn_ptr
    type(c_ptr) :: data_ptr
    integer(c_int) :: level

    fn_ptr = c_null_funptr
    data_ptr = c_null_ptr
    level = TETMESH_LOG_INFO
    if (present(callback)) fn_ptr = c_funloc(callback)
    if (present(user_data)) data_ptr = user_data
    if (present(max_level)) level = int(max_level, c_int)
    call finish(c_set_log_callback(mesh%handle, fn_ptr, data_ptr, level), stat)
  end subroutine tetmesh_set_log_callback

  ! ---- quality ----

  ! Max cost c_W over all tets; per_tet (optional) gets ntets values.
  subroutine tetmesh_cost(mesh, max_cost, per_tet, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    real(c_double), intent(out) :: max_cost
    real(c_double), intent(inout), optional, target :: per_tet(*)
    integer, intent(out), optional :: stat
    type(c_ptr) :: per_tet_ptr

    per_tet_ptr = c_null_ptr
    if (present(per_tet)) per_tet_ptr = c_loc(per_tet(1))
    call finish(c_cost(mesh%handle, per_tet_ptr, max_cost), stat)
  end subroutine tetmesh_cost

  subroutine tetmesh_quality(mesh, stats, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    type(tetmesh_quality_stats), intent(out) :: stats
    integer, intent(out), optional :: stat
    stats%struct_size = c_sizeof(stats)
    call finish(c_quality(mesh%handle, stats), stat)
  end subroutine tetmesh_quality

  ! Full validity check; bad_tet (optional) = offending tet (base 1) or -1.
  subroutine tetmesh_check(mesh, bad_tet, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int64_t), intent(out), optional :: bad_tet
    integer, intent(out), optional :: stat
    integer(c_int64_t) :: bad
    integer(c_int) :: status

    status = c_check(mesh%handle, bad)
    if (present(bad_tet)) bad_tet = bad
    call finish(status, stat)
  end subroutine tetmesh_check

  ! ---- arrays back ----

  subroutine tetmesh_get_sizes(mesh, nnodes, ntets, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int64_t), intent(out) :: nnodes, ntets
    integer, intent(out), optional :: stat
    call finish(c_get_sizes(mesh%handle, nnodes, ntets), stat)
  end subroutine tetmesh_get_sizes

  ! Copies the coordinates into xyz(3, nnodes).
  subroutine tetmesh_get_nodes(mesh, xyz, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    real(c_double), intent(inout) :: xyz(3, *)
    integer, intent(out), optional :: stat
    call finish(c_get_nodes(mesh%handle, xyz), stat)
  end subroutine tetmesh_get_nodes

  ! Copies the tets into tets(4, ntets) (base 1) and, if present, the region refs(ntets).
  subroutine tetmesh_get_tets(mesh, tets, refs, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int32_t), intent(inout) :: tets(4, *)
    integer(c_int32_t), intent(inout), optional, target :: refs(*)
    integer, intent(out), optional :: stat
    type(c_ptr) :: refs_ptr

    refs_ptr = c_null_ptr
    if (present(refs)) refs_ptr = c_loc(refs(1))
    call finish(c_get_tets(mesh%handle, tets, refs_ptr), stat)
  end subroutine tetmesh_get_tets

  ! Number of boundary triangles (hull, region interfaces and declared ones).
  subroutine tetmesh_get_boundary_sizes(mesh, ntri, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int64_t), intent(out) :: ntri
    integer, intent(out), optional :: stat
    call finish(c_get_boundary_sizes(mesh%handle, ntri), stat)
  end subroutine tetmesh_get_boundary_sizes

  ! Copies the boundary triangles into tris(3, ntri) (base 1) and, if present, tags(ntri).
  subroutine tetmesh_get_boundary(mesh, tris, tags, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int32_t), intent(inout) :: tris(3, *)
    integer(c_int32_t), intent(inout), optional, target :: tags(*)
    integer, intent(out), optional :: stat
    type(c_ptr) :: tags_ptr

    tags_ptr = c_null_ptr
    if (present(tags)) tags_ptr = c_loc(tags(1))
    call finish(c_get_boundary(mesh%handle, tris, tags_ptr), stat)
  end subroutine tetmesh_get_boundary

  subroutine tetmesh_get_fixed_node_count(mesh, n, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int64_t), intent(out) :: n
    integer, intent(out), optional :: stat
    call finish(c_get_fixed_node_count(mesh%handle, n), stat)
  end subroutine tetmesh_get_fixed_node_count

  ! Copies the fixed node ids (base 1, increasing) into nodes(n).
  subroutine tetmesh_get_fixed_nodes(mesh, nodes, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int32_t), intent(inout) :: nodes(*)
    integer, intent(out), optional :: stat
    call finish(c_get_fixed_nodes(mesh%handle, nodes), stat)
  end subroutine tetmesh_get_fixed_nodes

end module tetmesh
