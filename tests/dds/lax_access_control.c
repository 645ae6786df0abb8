/* A DDS Security access control plugin for the secure link's tests only: Cyclone's builtin
 * plugin (loaded from SITUATE_BUILTIN_AC) with some of its checks answered "allowed" without
 * asking it. It stands for a participant that does not honour access control:
 *   - init_lax_local_access_control: an attacker whose own DDS never refuses its own topics,
 *     writers and readers, although its permissions (validly signed) grant none of them; what
 *     it sends its peers (certificate, permissions, the governance's protection) is unchanged,
 *     so only a peer's check can stop it;
 *   - init_lax_remote_access_control: a robot that never checks a peer's permissions (the
 *     control: the attacker above then moves it).
 * C, not C++: Cyclone's plugin headers (ddsi internals) compile only as C. Never configure it
 * outside a test (tests/dds/secure_link_test.cpp). */
#include <dds/security/dds_security_api.h>
#include <dlfcn.h>
#include <stdio.h>

struct builtin {
  int tried;
  plugin_init init;
  plugin_finalize finalize;
};

/* The builtin library, opened on the first init and kept open (each domain's instance comes
 * from it, as from Cyclone's own load; Cyclone initialises plugins one domain at a time). */
static struct builtin* builtin(void) {
  static struct builtin b;
  if (!b.tried) {
    b.tried = 1;
    void* library = dlopen(SITUATE_BUILTIN_AC, RTLD_NOW | RTLD_LOCAL);
    if (library == NULL) {
      fprintf(stderr, "lax access control: cannot open %s: %s\n", SITUATE_BUILTIN_AC, dlerror());
      return &b;
    }
    /* POSIX's way to a function pointer from dlsym (ISO C has no object-to-function cast). */
    *(void**)&b.init = dlsym(library, "init_access_control");
    *(void**)&b.finalize = dlsym(library, "finalize_access_control");
  }
  return &b;
}

/* The answers that replace the builtin's: every argument is ignored, the answer is "allowed". */
static DDS_Security_boolean allow_create_endpoint(
    dds_security_access_control* instance, const DDS_Security_PermissionsHandle permissions,
    const DDS_Security_DomainId domain, const DDS_Security_char* topic_name,
    const DDS_Security_Qos* qos, const DDS_Security_PartitionQosPolicy* partition,
    const DDS_Security_DataTags* tags, DDS_Security_SecurityException* ex) {
  (void)instance, (void)permissions, (void)domain, (void)topic_name, (void)qos, (void)partition,
      (void)tags, (void)ex;
  return true;
}
static DDS_Security_boolean allow_create_topic(dds_security_access_control* instance,
                                               const DDS_Security_PermissionsHandle permissions,
                                               const DDS_Security_DomainId domain,
                                               const DDS_Security_char* topic_name,
                                               const DDS_Security_Qos* qos,
                                               DDS_Security_SecurityException* ex) {
  (void)instance, (void)permissions, (void)domain, (void)topic_name, (void)qos, (void)ex;
  return true;
}
static DDS_Security_boolean allow_local_register(dds_security_access_control* instance,
                                                 const DDS_Security_PermissionsHandle permissions,
                                                 const DDS_Security_Entity* writer,
                                                 const DDS_Security_DynamicData* key,
                                                 DDS_Security_SecurityException* ex) {
  (void)instance, (void)permissions, (void)writer, (void)key, (void)ex;
  return true;
}
static DDS_Security_boolean allow_local_dispose(dds_security_access_control* instance,
                                                const DDS_Security_PermissionsHandle permissions,
                                                const DDS_Security_Entity* writer,
                                                const DDS_Security_DynamicData key,
                                                DDS_Security_SecurityException* ex) {
  (void)instance, (void)permissions, (void)writer, (void)key, (void)ex;
  return true;
}
static DDS_Security_boolean allow_remote_participant(
    dds_security_access_control* instance, const DDS_Security_PermissionsHandle permissions,
    const DDS_Security_DomainId domain, const DDS_Security_ParticipantBuiltinTopicDataSecure* data,
    DDS_Security_SecurityException* ex) {
  (void)instance, (void)permissions, (void)domain, (void)data, (void)ex;
  return true;
}
static DDS_Security_boolean allow_remote_datawriter(
    dds_security_access_control* instance, const DDS_Security_PermissionsHandle permissions,
    const DDS_Security_DomainId domain, const DDS_Security_PublicationBuiltinTopicDataSecure* data,
    DDS_Security_SecurityException* ex) {
  (void)instance, (void)permissions, (void)domain, (void)data, (void)ex;
  return true;
}
static DDS_Security_boolean allow_remote_datareader(
    dds_security_access_control* instance, const DDS_Security_PermissionsHandle permissions,
    const DDS_Security_DomainId domain, const DDS_Security_SubscriptionBuiltinTopicDataSecure* data,
    DDS_Security_boolean* relay_only, DDS_Security_SecurityException* ex) {
  (void)instance, (void)permissions, (void)domain, (void)data, (void)ex;
  if (relay_only != NULL) *relay_only = false;
  return true;
}
static DDS_Security_boolean allow_remote_topic(dds_security_access_control* instance,
                                               const DDS_Security_PermissionsHandle permissions,
                                               const DDS_Security_DomainId domain,
                                               const DDS_Security_TopicBuiltinTopicData* data,
                                               DDS_Security_SecurityException* ex) {
  (void)instance, (void)permissions, (void)domain, (void)data, (void)ex;
  return true;
}
static DDS_Security_boolean allow_remote_register(dds_security_access_control* instance,
                                                  const DDS_Security_PermissionsHandle permissions,
                                                  const DDS_Security_Entity* reader,
                                                  const DDS_Security_InstanceHandle publication,
                                                  const DDS_Security_DynamicData key,
                                                  const DDS_Security_InstanceHandle handle,
                                                  DDS_Security_SecurityException* ex) {
  (void)instance, (void)permissions, (void)reader, (void)publication, (void)key, (void)handle,
      (void)ex;
  return true;
}
static DDS_Security_boolean allow_remote_dispose(dds_security_access_control* instance,
                                                 const DDS_Security_PermissionsHandle permissions,
                                                 const DDS_Security_Entity* reader,
                                                 const DDS_Security_InstanceHandle publication,
                                                 const DDS_Security_DynamicData key,
                                                 DDS_Security_SecurityException* ex) {
  (void)instance, (void)permissions, (void)reader, (void)publication, (void)key, (void)ex;
  return true;
}

/* The builtin plugin's instance, made by its own init. Its checks are then replaced in place:
 * its functions find their state through the instance pointer, which must stay theirs. */
static dds_security_access_control* init_builtin(const char* argument, void** context,
                                                 struct ddsi_domaingv* gv) {
  const struct builtin* b = builtin();
  if (b->init == NULL || b->finalize == NULL) return NULL;
  if (b->init(argument, context, gv) != 0) return NULL;
  return (dds_security_access_control*)*context;
}

int init_lax_local_access_control(const char* argument, void** context, struct ddsi_domaingv* gv);
int init_lax_remote_access_control(const char* argument, void** context, struct ddsi_domaingv* gv);
int finalize_lax_access_control(void* context);

int init_lax_local_access_control(const char* argument, void** context, struct ddsi_domaingv* gv) {
  dds_security_access_control* ac = init_builtin(argument, context, gv);
  if (ac == NULL) return -1;
  /* check_create_participant stays: the attacker's permissions do grant it the domain. */
  ac->check_create_datawriter = allow_create_endpoint;
  ac->check_create_datareader = allow_create_endpoint;
  ac->check_create_topic = allow_create_topic;
  ac->check_local_datawriter_register_instance = allow_local_register;
  ac->check_local_datawriter_dispose_instance = allow_local_dispose;
  return 0;
}

int init_lax_remote_access_control(const char* argument, void** context, struct ddsi_domaingv* gv) {
  dds_security_access_control* ac = init_builtin(argument, context, gv);
  if (ac == NULL) return -1;
  ac->check_remote_participant = allow_remote_participant;
  ac->check_remote_datawriter = allow_remote_datawriter;
  ac->check_remote_datareader = allow_remote_datareader;
  ac->check_remote_topic = allow_remote_topic;
  ac->check_remote_datawriter_register_instance = allow_remote_register;
  ac->check_remote_datawriter_dispose_instance = allow_remote_dispose;
  return 0;
}

int finalize_lax_access_control(void* context) {
  const struct builtin* b = builtin();
  return b->finalize == NULL ? -1 : b->finalize(context);
}
